#include "mpbench/backend/minco.hpp"

#include <algorithm>

namespace mpb {

void BandedSystem::create(int n, int lower, int upper) {
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  width_ = lower + upper + 1;
  data_.assign(static_cast<size_t>(n) * width_, 0.0);
}

void BandedSystem::set_zero() {
  std::fill(data_.begin(), data_.end(), 0.0);
}

void BandedSystem::factorize() {
  // Doolittle LU; fill-in stays inside the band because no rows are swapped.
  for (int k = 0; k < n_; ++k) {
    const double pivot = (*this)(k, k);
    const int i_end = std::min(k + lower_, n_ - 1), j_end = std::min(k + upper_, n_ - 1);
    for (int i = k + 1; i <= i_end; ++i) {
      double& l = (*this)(i, k);
      if (l == 0) continue;
      l /= pivot;
      for (int j = k + 1; j <= j_end; ++j) (*this)(i, j) -= l * (*this)(k, j);
    }
  }
}

void BandedSystem::solve(Eigen::MatrixX3d& b) const {
  for (int i = 0; i < n_; ++i)
    for (int j = std::max(0, i - lower_); j < i; ++j) b.row(i) -= (*this)(i, j) * b.row(j);
  for (int i = n_ - 1; i >= 0; --i) {
    for (int j = i + 1; j <= std::min(i + upper_, n_ - 1); ++j)
      b.row(i) -= (*this)(i, j) * b.row(j);
    b.row(i) /= (*this)(i, i);
  }
}

void BandedSystem::solve_adjoint(Eigen::MatrixX3d& b) const {
  // A^T = U^T L^T: forward with U^T, then backward with the unit L^T.
  for (int i = 0; i < n_; ++i) {
    for (int j = std::max(0, i - upper_); j < i; ++j) b.row(i) -= (*this)(j, i) * b.row(j);
    b.row(i) /= (*this)(i, i);
  }
  for (int i = n_ - 1; i >= 0; --i)
    for (int j = i + 1; j <= std::min(i + lower_, n_ - 1); ++j)
      b.row(i) -= (*this)(j, i) * b.row(j);
}

void MinJerkSpline::reset(const Eigen::Matrix3d& head_pva, const Eigen::Matrix3d& tail_pva,
                          int pieces) {
  pieces_ = pieces;
  head_ = head_pva;
  tail_ = tail_pva;
  A_.create(6 * pieces, 6, 6);
  b_.setZero(6 * pieces, 3);
  c_.setZero(6 * pieces, 3);
  T1_.setZero(pieces);
  T2_.setZero(pieces);
  T3_.setZero(pieces);
  T4_.setZero(pieces);
  T5_.setZero(pieces);
}

void MinJerkSpline::update(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
  const int N = pieces_;
  T1_ = T;
  T2_ = T1_.cwiseProduct(T1_);
  T3_ = T2_.cwiseProduct(T1_);
  T4_ = T2_.cwiseProduct(T2_);
  T5_ = T4_.cwiseProduct(T1_);
  A_.set_zero();
  b_.setZero();
  // Rows 0-2: start position, velocity, acceleration.
  A_(0, 0) = 1;
  A_(1, 1) = 1;
  A_(2, 2) = 2;
  b_.row(0) = head_.col(0).transpose();
  b_.row(1) = head_.col(1).transpose();
  b_.row(2) = head_.col(2).transpose();
  // Junction i: jerk and snap continuity first so that their leading coefficients land on the
  // diagonal, then the waypoint, then continuity of position, velocity and acceleration.
  for (int i = 0; i + 1 < N; ++i) {
    const int r = 6 * i + 3, c = 6 * i;
    A_(r, c + 3) = 6;
    A_(r, c + 4) = 24 * T1_(i);
    A_(r, c + 5) = 60 * T2_(i);
    A_(r, c + 9) = -6;
    A_(r + 1, c + 4) = 24;
    A_(r + 1, c + 5) = 120 * T1_(i);
    A_(r + 1, c + 10) = -24;
    for (int row : {r + 2, r + 3}) {
      A_(row, c) = 1;
      A_(row, c + 1) = T1_(i);
      A_(row, c + 2) = T2_(i);
      A_(row, c + 3) = T3_(i);
      A_(row, c + 4) = T4_(i);
      A_(row, c + 5) = T5_(i);
    }
    A_(r + 3, c + 6) = -1;
    A_(r + 4, c + 1) = 1;
    A_(r + 4, c + 2) = 2 * T1_(i);
    A_(r + 4, c + 3) = 3 * T2_(i);
    A_(r + 4, c + 4) = 4 * T3_(i);
    A_(r + 4, c + 5) = 5 * T4_(i);
    A_(r + 4, c + 7) = -1;
    A_(r + 5, c + 2) = 2;
    A_(r + 5, c + 3) = 6 * T1_(i);
    A_(r + 5, c + 4) = 12 * T2_(i);
    A_(r + 5, c + 5) = 20 * T3_(i);
    A_(r + 5, c + 8) = -2;
    b_.row(r + 2) = q.col(i).transpose();
  }
  // Last three rows: end position, velocity, acceleration.
  const int r = 6 * N - 3, c = 6 * N - 6, l = N - 1;
  A_(r, c) = 1;
  A_(r, c + 1) = T1_(l);
  A_(r, c + 2) = T2_(l);
  A_(r, c + 3) = T3_(l);
  A_(r, c + 4) = T4_(l);
  A_(r, c + 5) = T5_(l);
  A_(r + 1, c + 1) = 1;
  A_(r + 1, c + 2) = 2 * T1_(l);
  A_(r + 1, c + 3) = 3 * T2_(l);
  A_(r + 1, c + 4) = 4 * T3_(l);
  A_(r + 1, c + 5) = 5 * T4_(l);
  A_(r + 2, c + 2) = 2;
  A_(r + 2, c + 3) = 6 * T1_(l);
  A_(r + 2, c + 4) = 12 * T2_(l);
  A_(r + 2, c + 5) = 20 * T3_(l);
  b_.row(r) = tail_.col(0).transpose();
  b_.row(r + 1) = tail_.col(1).transpose();
  b_.row(r + 2) = tail_.col(2).transpose();

  A_.factorize();
  c_ = b_;
  A_.solve(c_);
}

double MinJerkSpline::energy() const {
  double e = 0;
  for (int i = 0; i < pieces_; ++i) {
    const auto c3 = c_.row(6 * i + 3), c4 = c_.row(6 * i + 4), c5 = c_.row(6 * i + 5);
    e += 36 * c3.squaredNorm() * T1_(i) + 144 * c3.dot(c4) * T2_(i) +
         (192 * c4.squaredNorm() + 240 * c3.dot(c5)) * T3_(i) + 720 * c4.dot(c5) * T4_(i) +
         720 * c5.squaredNorm() * T5_(i);
  }
  return e;
}

void MinJerkSpline::add_energy_gradient(Eigen::MatrixX3d& dK_dc, Eigen::VectorXd& dK_dT) const {
  for (int i = 0; i < pieces_; ++i) {
    const Eigen::RowVector3d c3 = c_.row(6 * i + 3), c4 = c_.row(6 * i + 4), c5 = c_.row(6 * i + 5);
    dK_dc.row(6 * i + 3) += 72 * c3 * T1_(i) + 144 * c4 * T2_(i) + 240 * c5 * T3_(i);
    dK_dc.row(6 * i + 4) += 144 * c3 * T2_(i) + 384 * c4 * T3_(i) + 720 * c5 * T4_(i);
    dK_dc.row(6 * i + 5) += 240 * c3 * T3_(i) + 720 * c4 * T4_(i) + 1440 * c5 * T5_(i);
    // d/dT of the integral is the integrand at T: ||jerk(T)||^2.
    dK_dT(i) += (6 * c3 + 24 * c4 * T1_(i) + 60 * c5 * T2_(i)).squaredNorm();
  }
}

void MinJerkSpline::propagate_gradient(Eigen::MatrixX3d& dK_dc, Eigen::VectorXd& dK_dT,
                                       Eigen::Matrix3Xd& dK_dq) const {
  // dK/dq = lambda rows of the waypoint equations; dK/dT -= lambda^T (dA/dT) c, where
  // A^T lambda = dK/dc. Row r of (dA/dT_i) c is the next derivative of the quantity row r
  // constrains, evaluated at the end of piece i.
  A_.solve_adjoint(dK_dc);
  const Eigen::MatrixX3d& lambda = dK_dc;
  for (int i = 0; i < pieces_; ++i) {
    const Eigen::RowVector3d c1 = c_.row(6 * i + 1), c2 = c_.row(6 * i + 2), c3 = c_.row(6 * i + 3),
                             c4 = c_.row(6 * i + 4), c5 = c_.row(6 * i + 5);
    const double t = T1_(i), t2 = T2_(i), t3 = T3_(i), t4 = T4_(i);
    const Eigen::RowVector3d vel = c1 + 2 * c2 * t + 3 * c3 * t2 + 4 * c4 * t3 + 5 * c5 * t4;
    const Eigen::RowVector3d acc = 2 * c2 + 6 * c3 * t + 12 * c4 * t2 + 20 * c5 * t3;
    const Eigen::RowVector3d jerk = 6 * c3 + 24 * c4 * t + 60 * c5 * t2;
    if (i + 1 < pieces_) {
      const int r = 6 * i + 3;
      const Eigen::RowVector3d snap = 24 * c4 + 120 * c5 * t;
      const Eigen::RowVector3d crackle = 120 * c5;
      dK_dT(i) -= lambda.row(r).dot(snap) + lambda.row(r + 1).dot(crackle) +
                  (lambda.row(r + 2) + lambda.row(r + 3)).dot(vel) + lambda.row(r + 4).dot(acc) +
                  lambda.row(r + 5).dot(jerk);
      dK_dq.col(i) = lambda.row(r + 2).transpose();
    } else {
      const int r = 6 * pieces_ - 3;
      dK_dT(i) -= lambda.row(r).dot(vel) + lambda.row(r + 1).dot(acc) + lambda.row(r + 2).dot(jerk);
    }
  }
}

Trajectory MinJerkSpline::trajectory() const {
  Trajectory out;
  for (int i = 0; i < pieces_; ++i) out.add_piece(T1_(i), c_.block<6, 3>(6 * i, 0).transpose());
  return out;
}

}  // namespace mpb

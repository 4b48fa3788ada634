#include "mpbench/backend/minco.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

Eigen::Matrix3d at_rest(const Eigen::Vector3d& p) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.col(0) = p;
  return m;
}

TEST(MinJerkSpline, OnePieceRestToRestIsClosedFormQuintic) {
  const Eigen::Vector3d p0(1, -2, 0.5), p1(4, 3, 2);
  const double T = 2.5;
  MinJerkSpline spline;
  spline.reset(at_rest(p0), at_rest(p1), 1);
  spline.update(Eigen::Matrix3Xd(3, 0), Eigen::VectorXd::Constant(1, T));
  const Trajectory traj = spline.trajectory();
  for (double t = 0; t <= T; t += 0.1) {
    const double s = t / T;
    const Eigen::Vector3d expected =
        p0 + (p1 - p0) * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    EXPECT_LT((traj.position(t) - expected).norm(), 1e-12);
  }
  // Energy of the quintic: 720 |p1 - p0|^2 / T^5.
  EXPECT_NEAR(spline.energy(), 720 * (p1 - p0).squaredNorm() / std::pow(T, 5), 1e-9);
}

// Minimum jerk through waypoints by a dense KKT solve that imposes only position, velocity and
// acceleration continuity: jerk and snap continuity must come out of the optimality conditions.
Eigen::MatrixX3d dense_min_jerk(const Eigen::Vector3d& p0, const Eigen::Vector3d& pf,
                                const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
  const int N = static_cast<int>(T.size()), n = 6 * N, m = 4 * N + 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), A = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < N; ++i)
    for (int k = 3; k < 6; ++k)
      for (int l = 3; l < 6; ++l) {
        const double dk = k * (k - 1) * (k - 2), dl = l * (l - 1) * (l - 2);
        H(6 * i + k, 6 * i + l) = dk * dl * std::pow(T(i), k + l - 5) / (k + l - 5);
      }
  auto row_at = [&](int piece, double s, int order) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    for (int k = order; k < 6; ++k) {
      double f = 1;
      for (int j = 0; j < order; ++j) f *= (k - j);
      r(6 * piece + k) = f * std::pow(s, k - order);
    }
    return r;
  };
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, 3);
  int r = 0;
  for (int o = 0; o < 3; ++o) A.row(r++) = row_at(0, 0, o);
  B.row(0) = p0.transpose();
  for (int i = 0; i + 1 < N; ++i) {
    A.row(r) = row_at(i, T(i), 0);
    B.row(r++) = q.col(i).transpose();
    A.row(r) = row_at(i + 1, 0, 0);
    B.row(r++) = q.col(i).transpose();
    for (int o = 1; o < 3; ++o) A.row(r++) = row_at(i, T(i), o) - row_at(i + 1, 0, o);
  }
  for (int o = 0; o < 3; ++o) A.row(r++) = row_at(N - 1, T(N - 1), o);
  B.row(r - 3) = pf.transpose();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + m, 3);
  rhs.bottomRows(m) = B;
  return K.fullPivLu().solve(rhs).topRows(n);
}

TEST(MinJerkSpline, SeveralPiecesMatchDenseKktSolve) {
  Rng rng(5);
  const int N = 6;
  Eigen::Matrix3Xd q(3, N - 1);
  for (int i = 0; i < N - 1; ++i) q.col(i) = rng.uniform_in_box({0, 0, 0}, {10, 5, 3});
  Eigen::VectorXd T(N);
  for (int i = 0; i < N; ++i) T(i) = rng.uniform(0.3, 2.0);
  const Eigen::Vector3d p0(0, 0, 1), pf(10, 5, 2);
  MinJerkSpline spline;
  spline.reset(at_rest(p0), at_rest(pf), N);
  spline.update(q, T);
  const Eigen::MatrixX3d expected = dense_min_jerk(p0, pf, q, T);
  EXPECT_LT((spline.coefficients() - expected).cwiseAbs().maxCoeff(),
            1e-6 * expected.cwiseAbs().maxCoeff());
}

TEST(MinJerkSpline, PropagatedGradientMatchesCentralDifferences) {
  Rng rng(9);
  const int N = 4;
  Eigen::Matrix3Xd q(3, N - 1);
  for (int i = 0; i < N - 1; ++i) q.col(i) = rng.uniform_in_box({0, 0, 0}, {4, 4, 4});
  Eigen::VectorXd T(N);
  for (int i = 0; i < N; ++i) T(i) = rng.uniform(0.5, 1.5);
  Eigen::MatrixX3d W(6 * N, 3);  // K = energy + <W, c>
  for (int i = 0; i < W.size(); ++i) W.data()[i] = rng.uniform(-1, 1);
  MinJerkSpline spline;
  spline.reset(at_rest({0, 0, 0}), at_rest({5, 5, 5}), N);
  auto cost = [&](const Eigen::Matrix3Xd& qq, const Eigen::VectorXd& TT) {
    spline.update(qq, TT);
    return spline.energy() + (W.array() * spline.coefficients().array()).sum();
  };
  cost(q, T);
  Eigen::MatrixX3d dc = W;
  Eigen::VectorXd dT = Eigen::VectorXd::Zero(N);
  Eigen::Matrix3Xd dq(3, N - 1);
  spline.add_energy_gradient(dc, dT);
  spline.propagate_gradient(dc, dT, dq);
  const double h = 1e-6;
  for (int i = 0; i < N; ++i) {
    Eigen::VectorXd Tp = T, Tm = T;
    Tp(i) += h;
    Tm(i) -= h;
    const double fd = (cost(q, Tp) - cost(q, Tm)) / (2 * h);
    EXPECT_NEAR(dT(i), fd, 1e-5 * std::max(1.0, std::abs(fd)));
  }
  for (int i = 0; i < N - 1; ++i)
    for (int d = 0; d < 3; ++d) {
      Eigen::Matrix3Xd qp = q, qm = q;
      qp(d, i) += h;
      qm(d, i) -= h;
      const double fd = (cost(qp, T) - cost(qm, T)) / (2 * h);
      EXPECT_NEAR(dq(d, i), fd, 1e-5 * std::max(1.0, std::abs(fd)));
    }
}

}  // namespace
}  // namespace mpb

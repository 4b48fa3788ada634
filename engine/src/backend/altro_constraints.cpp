#include "mpbench/backend/altro_constraints.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

constexpr int kThrustRows = 8;  // f_i >= min and f_i <= max for four rotors
constexpr double kSpeedEps = 1e-9;

}  // namespace

AltroConstraints::AltroConstraints(const std::vector<Polytope>& polytopes,
                                   const std::vector<int>& knot_polytope, const AltroBounds& bounds,
                                   const AltroPenalty& penalty)
    : polytopes_(&polytopes),
      knot_polytope_(knot_polytope),
      bounds_(bounds),
      options_(penalty),
      mu_(penalty.initial) {
  int largest = 0;
  lambda_.resize(knot_polytope_.size());
  for (size_t k = 0; k < knot_polytope_.size(); ++k) {
    const int rows = polytopes[knot_polytope_[k]].faces() + kThrustRows + 1;
    lambda_[k] = Eigen::VectorXd::Zero(rows);
    largest = std::max(largest, rows);
  }
  c_.resize(largest);
}

void AltroConstraints::evaluate(int k, const QuadrotorState& x, const Eigen::Vector4d& u,
                                Eigen::VectorXd& c) const {
  const Polytope& P = (*polytopes_)[knot_polytope_[k]];
  const int m = P.faces();
  // Rows that do not apply at this knot are set far inside so they never act.
  constexpr double kInactive = -1e9;
  if (has_state_constraints(k)) {
    c.head(m).noalias() = P.A * x.p - P.b;
    c[m + kThrustRows] = x.v.norm() - bounds_.v_max;
  } else {
    c.head(m).setConstant(kInactive);
    c[m + kThrustRows] = kInactive;
  }
  if (has_input_constraints(k)) {
    c.segment<4>(m) = bounds_.thrust_min - u.array();
    c.segment<4>(m + 4) = u.array() - bounds_.thrust_max;
  } else {
    c.segment<kThrustRows>(m).setConstant(kInactive);
  }
}

double AltroConstraints::value(int k, const QuadrotorState& x, const Eigen::Vector4d& u) const {
  const Eigen::VectorXd& lambda = lambda_[k];
  const int rows = static_cast<int>(lambda.size());
  evaluate(k, x, u, c_);
  double sum = 0;
  for (int i = 0; i < rows; ++i) {
    const double s = std::max(0.0, lambda[i] + mu_ * c_[i]);
    sum += (s * s - lambda[i] * lambda[i]) / (2 * mu_);
  }
  return sum;
}

void AltroConstraints::add_expansion(int k, const QuadrotorState& x, const Eigen::Vector4d& u,
                                     AltroError& lx, Eigen::Vector4d& lu, AltroStateMatrix& lxx,
                                     Eigen::Matrix4d& luu) const {
  const Eigen::VectorXd& lambda = lambda_[k];
  const Polytope& P = (*polytopes_)[knot_polytope_[k]];
  const int m = P.faces();
  evaluate(k, x, u, c_);
  // Corridor faces act on dp only.
  for (int i = 0; i < m; ++i) {
    const double s = lambda[i] + mu_ * c_[i];
    if (s <= 0) continue;
    const Eigen::Vector3d a = P.A.row(i).transpose();
    lx.segment<3>(0) += s * a;
    lxx.block<3, 3>(0, 0) += mu_ * a * a.transpose();
  }
  // Thrust bounds: -f_i + min <= 0 and f_i - max <= 0.
  for (int i = 0; i < kThrustRows; ++i) {
    const double s = lambda[m + i] + mu_ * c_[m + i];
    if (s <= 0) continue;
    const int rotor = i % 4;
    const double sign = i < 4 ? -1.0 : 1.0;
    lu[rotor] += s * sign;
    luu(rotor, rotor) += mu_;
  }
  // Speed: c = |v| - v_max, gradient n = v / |v|; its curvature (I - n n^T) / |v| is kept,
  // weighted by the (positive) multiplier estimate, so the Hessian stays positive.
  const double s = lambda[m + kThrustRows] + mu_ * c_[m + kThrustRows];
  const double speed = x.v.norm();
  if (s > 0 && speed > kSpeedEps) {
    const Eigen::Vector3d n = x.v / speed;
    lx.segment<3>(6) += s * n;
    lxx.block<3, 3>(6, 6) +=
        mu_ * n * n.transpose() + s / speed * (Eigen::Matrix3d::Identity() - n * n.transpose());
  }
}

void AltroConstraints::update_multipliers(const std::vector<QuadrotorState>& X,
                                          const std::vector<Eigen::Vector4d>& U) {
  for (int k = 0; k < knots(); ++k) {
    const Eigen::Vector4d& u = has_input_constraints(k) ? U[k] : U.back();
    evaluate(k, X[k], u, c_);
    Eigen::VectorXd& lambda = lambda_[k];
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = std::max(0.0, lambda[i] + mu_ * c_[i]);
  }
}

bool AltroConstraints::increase_penalty() {
  if (mu_ >= options_.max) return false;
  mu_ = std::min(options_.max, mu_ * options_.scaling);
  return true;
}

double AltroConstraints::max_violation(const std::vector<QuadrotorState>& X,
                                       const std::vector<Eigen::Vector4d>& U) const {
  double worst = 0;
  for (int k = 0; k < knots(); ++k) {
    const Eigen::Vector4d& u = has_input_constraints(k) ? U[k] : U.back();
    evaluate(k, X[k], u, c_);
    worst = std::max(worst, c_.head(lambda_[k].size()).maxCoeff());
  }
  return worst;
}

}  // namespace mpb

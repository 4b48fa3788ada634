#include "mpbench/backend/altro_constraints.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

// Row layout of a knot's constraints: 8 thrust bounds (f_i >= min, then f_i <= max), the speed,
// then the faces of the knot's polytope (their count depends on the polytope).
constexpr int kThrustRows = 8;
constexpr int kSpeedRow = kThrustRows;
constexpr int kFaceRow = kThrustRows + 1;
constexpr double kSpeedEps = 1e-9;

}  // namespace

AltroConstraints::AltroConstraints(const std::vector<Polytope>& polytopes,
                                   const std::vector<int>& knot_polytope,
                                   const std::vector<Eigen::Vector3d>& anchors,
                                   const AltroBounds& bounds, const AltroPenalty& penalty)
    : polytopes_(&polytopes),
      knot_polytope_(knot_polytope),
      bounds_(bounds),
      options_(penalty),
      mu_(penalty.initial) {
  int faces = 0;
  margin_.reserve(polytopes.size());
  for (const Polytope& P : polytopes) {
    Eigen::VectorXd m = Eigen::VectorXd::Constant(P.faces(), bounds.corridor_margin);
    for (const Eigen::Vector3d& a : anchors)
      if (P.contains(a, 1e-6)) m = m.cwiseMin((P.b - P.A * a).cwiseMax(0.0));
    margin_.push_back(std::move(m));
    faces = std::max(faces, P.faces());
  }
  // Sized for the largest polytope, so reassigning a knot allocates nothing.
  lambda_.assign(knot_polytope_.size(), Eigen::VectorXd::Zero(kFaceRow + faces));
  c_.resize(kFaceRow + faces);
}

int AltroConstraints::rows(int k) const {
  return kFaceRow + (*polytopes_)[knot_polytope_[k]].faces();
}

void AltroConstraints::evaluate(int k, const AltroState& x, Eigen::VectorXd& c) const {
  const int j = knot_polytope_[k];
  const Polytope& P = (*polytopes_)[j];
  if (k == 0) {  // the fixed start: rows set far inside so they never act
    c.head(rows(k)).setConstant(-1e9);
    return;
  }
  c.segment<4>(0) = bounds_.thrust_min - x.thrust.array();
  c.segment<4>(4) = x.thrust.array() - bounds_.thrust_max;
  c[kSpeedRow] = x.body.v.norm() - bounds_.v_max;
  c.segment(kFaceRow, P.faces()).noalias() = P.A * x.body.p - P.b + margin_[j];
}

double AltroConstraints::value(int k, const AltroState& x) const {
  const Eigen::VectorXd& lambda = lambda_[k];
  evaluate(k, x, c_);
  double sum = 0;
  for (int i = 0, n = rows(k); i < n; ++i) {
    const double s = std::max(0.0, lambda[i] + mu_ * c_[i]);
    sum += (s * s - lambda[i] * lambda[i]) / (2 * mu_);
  }
  return sum;
}

void AltroConstraints::add_expansion(int k, const AltroState& x, AltroError& lx,
                                     AltroStateMatrix& lxx) const {
  if (k == 0) return;
  const Eigen::VectorXd& lambda = lambda_[k];
  const Polytope& P = (*polytopes_)[knot_polytope_[k]];
  evaluate(k, x, c_);
  // Thrust bounds on the thrust part of the state: -f_i + min <= 0 and f_i - max <= 0.
  for (int i = 0; i < kThrustRows; ++i) {
    const double s = lambda[i] + mu_ * c_[i];
    if (s <= 0) continue;
    const int row = kAltroBodyErrorDim + i % 4;
    lx[row] += s * (i < 4 ? -1.0 : 1.0);
    lxx(row, row) += mu_;
  }
  // Speed: c = |v| - v_max, gradient n = v / |v|; its curvature (I - n n^T) / |v| is kept,
  // weighted by the (positive) multiplier estimate, so the Hessian stays positive.
  const double s = lambda[kSpeedRow] + mu_ * c_[kSpeedRow];
  const double speed = x.body.v.norm();
  if (s > 0 && speed > kSpeedEps) {
    const Eigen::Vector3d n = x.body.v / speed;
    lx.segment<3>(6) += s * n;
    lxx.block<3, 3>(6, 6) +=
        mu_ * n * n.transpose() + s / speed * (Eigen::Matrix3d::Identity() - n * n.transpose());
  }
  // Corridor faces act on dp only.
  for (int i = 0; i < P.faces(); ++i) {
    const double s = lambda[kFaceRow + i] + mu_ * c_[kFaceRow + i];
    if (s <= 0) continue;
    const Eigen::Vector3d a = P.A.row(i).transpose();
    lx.segment<3>(0) += s * a;
    lxx.block<3, 3>(0, 0) += mu_ * a * a.transpose();
  }
}

void AltroConstraints::update_multipliers(const std::vector<AltroState>& X) {
  for (int k = 0; k < knots(); ++k) {
    evaluate(k, X[k], c_);
    Eigen::VectorXd& lambda = lambda_[k];
    for (int i = 0, n = rows(k); i < n; ++i) lambda[i] = std::max(0.0, lambda[i] + mu_ * c_[i]);
  }
}

int AltroConstraints::reassign(const std::vector<AltroState>& X) {
  const int M = static_cast<int>(polytopes_->size());
  auto inside = [&](int j, const Eigen::Vector3d& p) {
    const Polytope& P = (*polytopes_)[j];
    return ((P.A * p - P.b + margin_[j]).array() <= 0).all();
  };
  int changed = 0, prev = knot_polytope_.front();
  for (int k = 1; k < knots(); ++k) {
    const int was = knot_polytope_[k];
    int j = std::max(was, prev);
    if (!inside(j, X[k].body.p)) {
      for (int c : {j - 1, j + 1, j + 2}) {
        if (c >= prev && c < M && inside(c, X[k].body.p)) {
          j = c;
          break;
        }
      }
    }
    if (j != was) {
      knot_polytope_[k] = j;
      lambda_[k].segment(kFaceRow, lambda_[k].size() - kFaceRow).setZero();
      ++changed;
    }
    prev = j;
  }
  return changed;
}

bool AltroConstraints::increase_penalty() {
  if (mu_ >= options_.max) return false;
  mu_ = std::min(options_.max, mu_ * options_.scaling);
  return true;
}

AltroViolation AltroConstraints::violation(const std::vector<AltroState>& X) const {
  AltroViolation worst;
  for (int k = 0; k < knots(); ++k) {
    evaluate(k, X[k], c_);
    worst.limits = std::max(worst.limits, c_.head(kFaceRow).maxCoeff());
    worst.corridor = std::max(worst.corridor, c_.segment(kFaceRow, rows(k) - kFaceRow).maxCoeff());
  }
  return worst;
}

double AltroConstraints::max_violation(const std::vector<AltroState>& X) const {
  const AltroViolation v = violation(X);
  return std::max(v.limits, v.corridor);
}

}  // namespace mpb

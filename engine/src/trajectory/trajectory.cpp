#include "mpbench/trajectory/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

#include "mpbench/trajectory/polynomial.hpp"

namespace mpb {

void Trajectory::add_piece(double duration, const Coefficients& coefficients) {
  if (!(duration > 0)) throw std::invalid_argument("Trajectory: piece duration must be positive");
  starts_.push_back(total_);
  durations_.push_back(duration);
  coefficients_.push_back(coefficients);
  total_ += duration;
}

Trajectory Trajectory::from_knots(const std::vector<double>& t,
                                  const std::vector<Eigen::Vector3d>& p,
                                  const std::vector<Eigen::Vector3d>& v,
                                  const std::vector<Eigen::Vector3d>& a) {
  if (t.size() < 2 || p.size() != t.size() || v.size() != t.size() || a.size() != t.size())
    throw std::invalid_argument("Trajectory::from_knots: need >= 2 knots of equal lengths");
  Trajectory out;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const double T = t[k + 1] - t[k];
    // Quintic with p, v, a given at both ends; solve for c3..c5 in closed form.
    const Eigen::Vector3d c0 = p[k], c1 = v[k], c2 = 0.5 * a[k];
    const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    const Eigen::Vector3d dp = p[k + 1] - (c0 + c1 * T + c2 * T2);
    const Eigen::Vector3d dv = v[k + 1] - (c1 + 2 * c2 * T);
    const Eigen::Vector3d da = a[k + 1] - 2 * c2;
    const Eigen::Vector3d c3 = (10 * dp - 4 * dv * T + 0.5 * da * T2) / T3;
    const Eigen::Vector3d c4 = (-15 * dp + 7 * dv * T - da * T2) / T4;
    const Eigen::Vector3d c5 = (6 * dp - 3 * dv * T + 0.5 * da * T2) / T5;
    Coefficients c(3, 6);
    c << c0, c1, c2, c3, c4, c5;
    out.add_piece(T, c);
  }
  return out;
}

Eigen::Vector3d Trajectory::derivative(double t, int order) const {
  if (empty()) return Eigen::Vector3d::Zero();
  t = std::clamp(t, 0.0, total_);
  auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
  const size_t i = static_cast<size_t>(std::max<ptrdiff_t>(0, (it - starts_.begin()) - 1));
  return polynomial_derivative(coefficients_[i], std::min(t - starts_[i], durations_[i]), order);
}

std::vector<TrajectorySample> Trajectory::sample(double dt) const {
  std::vector<TrajectorySample> out;
  if (empty() || !(dt > 0)) return out;
  const int n = static_cast<int>(total_ / dt);
  out.reserve(n + 2);
  auto push = [&](double t) {
    out.push_back({t, position(t), velocity(t), acceleration(t), jerk(t)});
  };
  for (int k = 0; k <= n; ++k) push(k * dt);
  if (total_ - n * dt > 1e-9) push(total_);
  return out;
}

}  // namespace mpb

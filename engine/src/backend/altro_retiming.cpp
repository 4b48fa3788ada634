#include "mpbench/backend/altro_retiming.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {

void PlanCurve::evaluate(double tau, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  const std::vector<TimedState>& S = *s_;
  tau = std::clamp(tau, start(), end());
  size_t i =
      static_cast<size_t>(std::upper_bound(S.begin(), S.end(), tau,
                                           [](double t, const TimedState& s) { return t < s.t; }) -
                          S.begin());
  i = i == 0 ? 0 : i - 1;
  if (i + 1 >= S.size() || S[i + 1].t <= S[i].t) {
    p = S[i].p;
    v = S[i].v;
    return;
  }
  const double h = S[i + 1].t - S[i].t;
  const double f = std::clamp((tau - S[i].t) / h, 0.0, 1.0);
  const double f2 = f * f, f3 = f2 * f;
  const Eigen::Vector3d &p0 = S[i].p, &p1 = S[i + 1].p;
  const Eigen::Vector3d m0 = h * S[i].v, m1 = h * S[i + 1].v;
  p = (2 * f3 - 3 * f2 + 1) * p0 + (f3 - 2 * f2 + f) * m0 + (-2 * f3 + 3 * f2) * p1 +
      (f3 - f2) * m1;
  v = ((6 * f2 - 6 * f) * p0 + (3 * f2 - 4 * f + 1) * m0 + (-6 * f2 + 6 * f) * p1 +
       (3 * f2 - 2 * f) * m1) /
      h;
}

PlanRetiming::PlanRetiming(const PlanCurve& plan, double v_max, double a_brake, double step) {
  const double T = plan.end() - plan.start();
  const int M = std::max(1, static_cast<int>(std::ceil(T / step - 1e-9)));
  std::vector<double> speed(M + 1), length(M + 1, 0.0);
  Eigen::Vector3d p, v, prev = Eigen::Vector3d::Zero();
  for (int j = 0; j <= M; ++j) {
    tau_.push_back(plan.start() + std::min(j * step, T));
    plan.evaluate(tau_[j], p, v);
    speed[j] = v.norm();
    if (j > 0) length[j] = length[j - 1] + (p - prev).norm();
    prev = p;
  }
  // Profile u and rate u / |v|; where the plan is (nearly) at rest its clock runs unchanged.
  constexpr double kRest = 1e-6;
  std::vector<double> u(M + 1);
  rate_.resize(M + 1);
  for (int j = 0; j <= M; ++j) {
    const double left = std::max(0.0, length[M] - length[j]);
    u[j] = std::min({speed[j], v_max, std::sqrt(2 * a_brake * left)});
    rate_[j] = speed[j] > kRest ? u[j] / speed[j] : 1.0;
  }
  // Retimed clock: each plan-time slice takes its length over the mean profile speed (finite at
  // the end, where u falls to zero like the square root of the distance left).
  t_.assign(M + 1, 0.0);
  for (int j = 0; j < M; ++j) {
    const double dtau = tau_[j + 1] - tau_[j];
    const double mean_speed = 0.5 * (speed[j] + speed[j + 1]), mean_u = 0.5 * (u[j] + u[j + 1]);
    const double dt = mean_speed > kRest && mean_u > kRest ? dtau * mean_speed / mean_u : dtau;
    t_[j + 1] = t_[j] + dt;
  }
}

void PlanRetiming::lookup(double t, double& tau, double& rate) const {
  if (t <= 0) {
    tau = tau_.front();
    rate = rate_.front();
    return;
  }
  if (t >= t_.back()) {
    tau = tau_.back();
    rate = rate_.back();
    return;
  }
  const size_t j = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double f = t_[j + 1] > t_[j] ? (t - t_[j]) / (t_[j + 1] - t_[j]) : 0.0;
  tau = tau_[j] + f * (tau_[j + 1] - tau_[j]);
  rate = rate_[j] + f * (rate_[j + 1] - rate_[j]);
}

}  // namespace mpb

#include "mpbench/backend/altro_retiming.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>  // Vector3d::cross

namespace mpb {
namespace {

// Linear interpolation of y over increasing x at value v (clamped to the ends).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const size_t j = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin()) - 1;
  const double f = x[j + 1] > x[j] ? (v - x[j]) / (x[j + 1] - x[j]) : 0.0;
  return y[j] + f * (y[j + 1] - y[j]);
}

// sqrt(a / kappa) at arc length s of a polyline, kappa its turning over `window` metres either
// side (PathTiming's comment); +inf on a straight stretch.
double turn_speed_limit(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& cum,
                        double s, double window, double a) {
  const double L = cum.back();
  const Eigen::Vector3d p = point_at_arc_length(path, cum, s);
  const Eigen::Vector3d in = p - point_at_arc_length(path, cum, std::max(0.0, s - window));
  const Eigen::Vector3d out = point_at_arc_length(path, cum, std::min(L, s + window)) - p;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (in.norm() < 1e-9 || out.norm() < 1e-9) return kInf;
  const double kappa =
      std::atan2(in.cross(out).norm(), in.dot(out)) / (0.5 * (in.norm() + out.norm()));
  return kappa > 1e-9 ? std::sqrt(a / kappa) : kInf;
}

// Speeds along arc length (v[j] at s[j]) lowered until v^2 changes by at most 2 a ds per slice,
// forwards and backwards: the fastest profile below v that accelerates and brakes within a.
void limit_acceleration(const std::vector<double>& s, double a, std::vector<double>& v) {
  for (size_t j = 1; j < v.size(); ++j)
    v[j] = std::min(v[j], std::sqrt(v[j - 1] * v[j - 1] + 2 * a * (s[j] - s[j - 1])));
  for (size_t j = v.size() - 1; j-- > 0;)
    v[j] = std::min(v[j], std::sqrt(v[j + 1] * v[j + 1] + 2 * a * (s[j + 1] - s[j])));
}

}  // namespace

Eigen::Vector3d point_at_arc_length(const std::vector<Eigen::Vector3d>& path,
                                    const std::vector<double>& cum, double s) {
  if (s <= 0) return path.front();
  if (s >= cum.back()) return path.back();
  const size_t i = static_cast<size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());
  const double seg = cum[i] - cum[i - 1];
  const double f = seg > 0 ? (s - cum[i - 1]) / seg : 0.0;
  return path[i - 1] + f * (path[i] - path[i - 1]);
}

PathTiming::PathTiming(const std::vector<Eigen::Vector3d>& path, double v_cruise, double a_max,
                       double turn_window, double step) {
  std::vector<double> cum(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) cum[i] = cum[i - 1] + (path[i] - path[i - 1]).norm();
  const double L = cum.back();
  const int M = std::max(1, static_cast<int>(std::ceil(L / step - 1e-9)));
  s_.resize(M + 1);
  std::vector<double> v(M + 1, v_cruise);
  for (int j = 0; j <= M; ++j) {
    s_[j] = L * j / M;
    if (turn_window > 0)
      v[j] = std::min(v[j], turn_speed_limit(path, cum, s_[j], turn_window, a_max));
  }
  // At rest at both ends; speed changes of at most a_max per metre (v^2 grows by 2 a ds).
  v.front() = v.back() = 0;
  limit_acceleration(s_, a_max, v);
  const double ds = L / M;
  // Each slice at constant acceleration between its end speeds takes 2 ds / (v_j + v_j+1).
  t_.assign(M + 1, 0.0);
  for (int j = 0; j < M; ++j) t_[j + 1] = t_[j] + 2 * ds / std::max(v[j] + v[j + 1], 1e-9);
}

double PathTiming::arc_length_at(double t) const {
  return interpolate(t_, s_, t);
}

double PathTiming::time_at(double s) const {
  return interpolate(s_, t_, s);
}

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

PlanRetiming::PlanRetiming(const PlanCurve& plan, double v_max, double a_brake,
                           const Options& options) {
  const double step = options.step;
  const double T = plan.end() - plan.start();
  const int M = std::max(1, static_cast<int>(std::ceil(T / step - 1e-9)));
  std::vector<double> speed(M + 1), length(M + 1, 0.0);
  std::vector<Eigen::Vector3d> points(M + 1);
  Eigen::Vector3d v;
  for (int j = 0; j <= M; ++j) {
    tau_.push_back(plan.start() + std::min(j * step, T));
    plan.evaluate(tau_[j], points[j], v);
    speed[j] = v.norm();
    if (j > 0) length[j] = length[j - 1] + (points[j] - points[j - 1]).norm();
  }
  // A plan crawls when its mean speed is below crawl_speed; then it is flown at least at the pace,
  // its turns measured on the paced window.
  const bool crawls = length[M] < options.crawl_speed * T && options.pace > 0;
  const double pace = crawls ? options.pace : 0.0;
  const double turn_window = crawls ? options.paced_turn_window : options.turn_window;
  // Profile u: the plan's speed, raised to the pace where the plan is slower (never at the start,
  // which is the vehicle's own state), capped by v_max, the turns and the braking distance.
  std::vector<double> u(M + 1);
  for (int j = 0; j <= M; ++j) {
    const double left = std::max(0.0, length[M] - length[j]);
    const double wanted = j == 0 ? speed[j] : std::max(speed[j], pace);
    u[j] = std::min({wanted, v_max, std::sqrt(2 * a_brake * left)});
    if (turn_window > 0)
      u[j] = std::min(u[j], turn_speed_limit(points, length, length[j], turn_window, a_brake));
  }
  if (turn_window > 0 || pace > 0) limit_acceleration(length, a_brake, u);
  speed_ = u;
  // Retimed clock: each plan-time slice takes its length over the mean profile speed (finite at
  // the end, where u falls to zero like the square root of the distance left). Where the plan is
  // (nearly) at rest its clock runs unchanged, unless a pace is set: then a rest is skipped, as a
  // slice of no length takes no time at a positive speed.
  constexpr double kRest = 1e-6;
  t_.assign(M + 1, 0.0);
  for (int j = 0; j < M; ++j) {
    const double dtau = tau_[j + 1] - tau_[j];
    const double mean_speed = 0.5 * (speed[j] + speed[j + 1]), mean_u = 0.5 * (u[j] + u[j + 1]);
    double dt = dtau;
    if (mean_speed > kRest && mean_u > kRest)
      dt = dtau * mean_speed / mean_u;
    else if (pace > 0 && mean_u > kRest)
      dt = (length[j + 1] - length[j]) / mean_u;
    t_[j + 1] = t_[j] + dt;
  }
}

void PlanRetiming::lookup(double t, double& tau, double& speed) const {
  if (t <= 0) {
    tau = tau_.front();
    speed = speed_.front();
    return;
  }
  if (t >= t_.back()) {
    tau = tau_.back();
    speed = speed_.back();
    return;
  }
  const size_t j = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double f = t_[j + 1] > t_[j] ? (t - t_[j]) / (t_[j + 1] - t_[j]) : 0.0;
  tau = tau_[j] + f * (tau_[j + 1] - tau_[j]);
  speed = speed_[j] + f * (speed_[j + 1] - speed_[j]);
}

}  // namespace mpb

#include "mpbench/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpbench/backend/flatness.hpp"

namespace mpb {

double jerk_squared_integral(const Trajectory& t) {
  double total = 0;
  for (int i = 0; i < t.pieces(); ++i) {
    const Trajectory::Coefficients& c = t.piece_coefficients(i);
    const double T = t.piece_duration(i);
    // Jerk coefficients: J_k = (k+3)(k+2)(k+1) c_(k+3) multiplies s^k.
    const int n = static_cast<int>(c.cols()) - 3;
    if (n <= 0) continue;
    Eigen::Matrix3Xd J(3, n);
    for (int k = 0; k < n; ++k) J.col(k) = double(k + 3) * (k + 2) * (k + 1) * c.col(k + 3);
    const Eigen::MatrixXd gram = J.transpose() * J;
    // Powers T^(m+1) / (m+1) for m = k + l in [0, 2n - 2].
    double piece = 0;
    for (int k = 0; k < n; ++k)
      for (int l = 0; l < n; ++l) {
        const int m = k + l + 1;
        piece += gram(k, l) * std::pow(T, m) / m;
      }
    total += piece;
  }
  return total;
}

double jerk_root_integral_per_duration(const Trajectory& t) {
  if (t.empty() || !(t.duration() > 0)) return 0;
  return std::sqrt(jerk_squared_integral(t)) / t.duration();
}

CollisionReport check_collision(const Trajectory& t, const VoxelMap& uninflated,
                                double robot_radius, double max_step_m) {
  return ClearanceMap(uninflated).check(t, robot_radius, max_step_m);
}

CollisionReport check_flown(const ClearanceMap& map, const SimResult& flight, double robot_radius,
                            double max_step_m) {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> times;
  points.reserve(flight.samples.size());
  times.reserve(flight.samples.size());
  for (const SimSample& s : flight.samples) {
    points.push_back(s.p);
    times.push_back(s.t);
  }
  return map.check_path(points, times, robot_radius, max_step_m);
}

bool LimitReport::within(const RobotLimits& l, double tolerance) const {
  return max_speed <= l.v_max * (1 + tolerance) && max_thrust <= l.max_thrust * (1 + tolerance) &&
         min_thrust >= l.min_thrust - tolerance * l.max_thrust;
}

LimitReport check_limits(const Trajectory& t, const RobotLimits& limits, double dt) {
  LimitReport r;
  if (t.empty() || !(dt > 0)) return r;
  r.min_thrust = std::numeric_limits<double>::infinity();
  const FlatThrust flat(limits.mass, limits.gravity);
  auto visit = [&](double time) {
    const Eigen::Vector3d v = t.velocity(time), a = t.acceleration(time);
    const double thrust = flat.thrust(a);
    r.max_speed = std::max(r.max_speed, v.norm());
    r.max_acceleration = std::max(r.max_acceleration, a.norm());
    r.max_thrust = std::max(r.max_thrust, thrust);
    r.min_thrust = std::min(r.min_thrust, thrust);
  };
  const double T = t.duration();
  const long n = static_cast<long>(std::floor(T / dt));
  for (long k = 0; k <= n; ++k) visit(std::min(T, static_cast<double>(k) * dt));
  // Piece boundaries (where a back-end's constraint is often active) and the end point.
  double start = 0;
  for (int i = 0; i < t.pieces(); ++i) {
    start += t.piece_duration(i);
    visit(std::min(start, T));
  }
  return r;
}

}  // namespace mpb

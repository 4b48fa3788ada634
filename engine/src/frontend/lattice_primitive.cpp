#include "mpbench/frontend/lattice_primitive.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

constexpr double kDurationRatio = 1.05;
constexpr double kShortestDuration = 0.02;  // s; below this the cubic is numerically stiff
constexpr int kSpeedSamples = 16;

// Cubic coefficients for duration T (per axis: c2 T^2 + c3 T^3 = d, 2 c2 T + 3 c3 T^2 = e).
void coefficients(const LatticeState& from, const LatticeState& to, double T, Eigen::Vector3d& c2,
                  Eigen::Vector3d& c3) {
  const Eigen::Vector3d d = to.p - from.p - from.v * T;
  const Eigen::Vector3d e = to.v - from.v;
  c3 = (e * T - 2 * d) / (T * T * T);
  c2 = (3 * d - e * T) / (T * T);
}

bool feasible(const LatticePrimitive& m, const PrimitiveLimits& limits) {
  const double a_peak = std::max(m.acceleration(0).norm(), m.acceleration(m.duration).norm());
  if (a_peak > limits.a_max) return false;
  const double h = m.duration / kSpeedSamples;
  double previous = m.v0.norm();
  for (int k = 1; k <= kSpeedSamples; ++k) {
    const double speed = m.velocity(k * h).norm();
    // Between two samples the speed can exceed their mean by at most a_peak * h / 2.
    if (0.5 * (previous + speed) + 0.5 * a_peak * h > limits.v_max) return false;
    previous = speed;
  }
  return true;
}

}  // namespace

double primitive_cost_lower_bound(const LatticeState& from, const LatticeState& to,
                                  const PrimitiveLimits& limits) {
  const double t =
      std::max((to.p - from.p).norm() / limits.v_max, (to.v - from.v).norm() / limits.a_max);
  return limits.rho * std::max(t, kShortestDuration);
}

std::optional<LatticePrimitive> solve_primitive(const LatticeState& from, const LatticeState& to,
                                                const PrimitiveLimits& limits) {
  std::optional<LatticePrimitive> best;
  LatticePrimitive m;
  m.p0 = from.p;
  m.v0 = from.v;
  for (double T = primitive_cost_lower_bound(from, to, limits) / limits.rho;
       T <= limits.max_duration; T *= kDurationRatio) {
    // Energy is never negative, so no longer duration can beat the best cost found.
    if (best && limits.rho * T >= best->cost) break;
    m.duration = T;
    coefficients(from, to, T, m.c2, m.c3);
    if (!feasible(m, limits)) continue;
    // int_0^T |2 c2 + 6 c3 t|^2 dt, per axis summed.
    const double energy = 4 * m.c2.squaredNorm() * T + 12 * m.c2.dot(m.c3) * T * T +
                          12 * m.c3.squaredNorm() * T * T * T;
    m.cost = limits.rho * T + energy;
    if (!best || m.cost < best->cost) best = m;
  }
  return best;
}

}  // namespace mpb

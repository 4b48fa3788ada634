#pragma once
// The motion primitive of the dispersion lattice: a 3-D double integrator (state p, v; input a)
// steered between two states by the cubic p(t) = p0 + v0 t + c2 t^2 + c3 t^3 per axis, which is
// the minimum-acceleration-energy trajectory for a fixed duration T. Its cost is the linear
// quadratic minimum-time cost rho * T + int |a|^2 dt (Liu et al. 2017), minimised over T subject
// to ||v(t)|| <= v_max and ||a(t)|| <= a_max along the whole primitive.
#include <optional>

#include <Eigen/Core>

namespace mpb {

struct LatticeState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  bool operator==(const LatticeState&) const = default;
};

struct PrimitiveLimits {
  double v_max = 3.0;
  double a_max = 2.0;
  double rho = 1000.0;      // cost of one second, in (m/s^2)^2 s; large = close to minimum time
  double max_duration = 3;  // s; longer connections are not primitives
};

struct LatticePrimitive {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero(), c3 = Eigen::Vector3d::Zero();
  double duration = 0;
  double cost = 0;

  Eigen::Vector3d position(double t) const { return p0 + t * (v0 + t * (c2 + t * c3)); }
  Eigen::Vector3d velocity(double t) const { return v0 + t * (2 * c2 + 3 * t * c3); }
  Eigen::Vector3d acceleration(double t) const { return 2 * c2 + 6 * t * c3; }
  bool operator==(const LatticePrimitive&) const = default;
};

// A cost no primitive from `from` to `to` can beat: rho times the shortest time the limits
// allow for the position and velocity changes (the energy term is never negative).
double primitive_cost_lower_bound(const LatticeState& from, const LatticeState& to,
                                  const PrimitiveLimits& limits);

// The cheapest feasible primitive, searching durations on a geometric grid (ratio 1.05) from the
// lower bound up to max_duration; nothing when none is feasible. The velocity bound is checked
// rigorously (sampled speeds plus the Lipschitz slack ||a|| h / 2 between samples), the
// acceleration bound exactly (a is linear in t, so its norm peaks at an end).
std::optional<LatticePrimitive> solve_primitive(const LatticeState& from, const LatticeState& to,
                                                const PrimitiveLimits& limits);

}  // namespace mpb

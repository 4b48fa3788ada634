#pragma once
// A motion primitive of an integrator chain: from state (p0, v0, a0), the constant jerk j applied
// for duration T,
//   p(t) = p0 + v0 t + a0 t^2 / 2 + j t^3 / 6,  v(t) = v0 + a0 t + j t^2 / 2,  a(t) = a0 + j t.
// MPL's two input orders (Liu et al. 2017): with acceleration inputs (double integrator) the
// input is a0 and j = 0; with jerk inputs (triple integrator) the input is j. The LQMT cost (eq. 5)
// is (|u|^2 + rho) T for the input u of the primitive's order.
#include <vector>

#include <Eigen/Core>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

enum class PrimitiveInput { acceleration, jerk };

struct MotionPrimitive {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
  double duration = 0;
  Eigen::Vector3d j = Eigen::Vector3d::Zero();
  PrimitiveInput input = PrimitiveInput::acceleration;

  Eigen::Vector3d position(double t) const { return p0 + (v0 + (a0 / 2 + j * (t / 6)) * t) * t; }
  Eigen::Vector3d velocity(double t) const { return v0 + (a0 + j * (t / 2)) * t; }
  Eigen::Vector3d acceleration(double t) const { return a0 + j * t; }
  double cost(double rho) const {
    const Eigen::Vector3d& u = input == PrimitiveInput::jerk ? j : a0;
    return (u.squaredNorm() + rho) * duration;
  }
  // max over [0, T] of |v_i(t)| per axis: the ends, and for a jerk primitive the turning point
  // of the quadratic v_i when it falls inside.
  Eigen::Vector3d peak_speed() const;
  // An upper bound on max over [0, T] of ||v(t)||: exact with j = 0 (v is linear in t, its norm
  // convex, so an end holds the maximum); with a jerk, the norm of the per-axis peaks.
  double peak_speed_bound() const;

  // Samples at equal time steps, both ends included, spaced no more than `spacing` apart along
  // the curve (the arc length is bounded by the largest speed times the duration).
  std::vector<Eigen::Vector3d> samples(double spacing) const;
  // True when every chord between consecutive samples passes VoxelMap::segment_free. The
  // samples are what the planner returns as waypoints, so the waypoint path is free too.
  bool collision_free(const VoxelMap& map, double spacing) const;
};

}  // namespace mpb

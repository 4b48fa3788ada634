#pragma once
// A motion primitive of the double integrator: from state (p0, v0), the constant acceleration a
// applied for duration T, p(t) = p0 + v0 t + a t^2 / 2, v(t) = v0 + a t. Its LQMT cost
// (Liu et al. 2017, eq. 5 with the input u = a) is (|a|^2 + rho) T.
#include <vector>

#include <Eigen/Core>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct MotionPrimitive {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double duration = 0;

  Eigen::Vector3d position(double t) const { return p0 + (v0 + 0.5 * t * a) * t; }
  Eigen::Vector3d velocity(double t) const { return v0 + a * t; }
  double cost(double rho) const { return (a.squaredNorm() + rho) * duration; }

  // Samples at equal time steps, both ends included, spaced no more than `spacing` apart along
  // the curve (the arc length is bounded by the largest speed times the duration).
  std::vector<Eigen::Vector3d> samples(double spacing) const;
  // True when every chord between consecutive samples passes VoxelMap::segment_free. The
  // samples are what the planner returns as waypoints, so the waypoint path is free too.
  bool collision_free(const VoxelMap& map, double spacing) const;
};

}  // namespace mpb

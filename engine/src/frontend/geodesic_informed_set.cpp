#include "mpbench/frontend/geodesic_informed_set.hpp"

namespace mpb {

GeodesicInformedSet::GeodesicInformedSet(const VoxelMap& map, const Eigen::Vector3d& start,
                                         const Eigen::Vector3d& goal, double goal_radius,
                                         double cell, double factor)
    : to_start_(map, start, 0.0, cell),
      to_goal_(map, goal, goal_radius, cell),
      lo_(map.origin()),
      hi_(map.max_corner()) {
  budget_ = factor * to_goal_(start) + 2 * to_goal_.cell();
}

}  // namespace mpb

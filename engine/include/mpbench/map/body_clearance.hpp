#pragma once
// The robot's body against the un-inflated map: a ball of `radius` that must stay clear of every
// occupied cell, each cell taken as a solid box (the conservative reading of a voxel, as the
// trial's collision check uses). The problem filter keeps start and goal clear; the corridor
// keeps every polytope clear (corridor/box_clearance.hpp).
#include <Eigen/Core>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct BodyClearance {
  const VoxelMap* obstacles = nullptr;  // the un-inflated map; none: no body check
  double radius = 0;                    // m
};

// Distance from p to the nearest occupied cell box of `obstacles` when it is below `horizon`;
// otherwise `horizon`. 0 outside the map. Visits the cells within `horizon` of p.
double point_clearance(const VoxelMap& obstacles, const Eigen::Vector3d& p, double horizon);

}  // namespace mpb

#pragma once
// Clearance of a spherical robot against the un-inflated occupancy grid: the collision half of
// the paper's "total success" (section V-A: robot radius 0.2 m, the trajectory sampled every
// <= 0.05 m). Build one ClearanceMap per map and reuse it for every trial on that map.
//
// Obstacles are the occupied voxels taken as solid boxes (the conservative choice: a voxel's
// corner is sqrt(3)/2 cells from its centre). The clearance of a point is its Euclidean distance
// to the nearest occupied box. An exact distance transform of the occupied cell centres, built
// once, answers most queries with a lower bound; only points whose bound is below the radius of
// interest look at the boxes around them, so the answer is exact where it matters.
// The floor of the map box (its lowest face) is an obstacle too: it is the ground of every
// generated map, and a body that overlaps it has crashed (until session 5 only a centre below it
// collided, and a flight 1 cm above the floor of an obstacle map with most of the body under it
// passed; docs/simulator.md, "Metrics and checks"). The other faces are where the map ends, not
// walls: a robot centre outside the map box is a collision, a body that overlaps them is not.
#include <vector>

#include <Eigen/Core>

#include "mpbench/map/voxel_map.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

struct CollisionReport {
  bool collision = false;
  // Smallest clearance over the samples: exact when below radius + 2 cells, otherwise a lower
  // bound that is at least that; 0 for a sample outside the map; capped at the map's diagonal
  // (an empty map).
  double min_clearance_m = 0;
  double t_first = -1;  // time of the first colliding sample (s), -1 when none
  int samples = 0;      // how many points were checked
};

class ClearanceMap {
 public:
  ClearanceMap() = default;
  // One exact Euclidean distance transform of `uninflated`: O(cells) time, 4 bytes per cell
  // (plus a copy of the occupancy).
  // `floor_is_obstacle` false: the floor is only where the map ends, as the other faces are.
  explicit ClearanceMap(const VoxelMap& uninflated, bool floor_is_obstacle = true);

  const VoxelMap& map() const { return map_; }

  // Distance from p to the nearest occupied voxel box or the floor: exact when below
  // `horizon`, otherwise a lower bound >= horizon (capped at the map diagonal). 0 outside the map.
  double clearance(const Eigen::Vector3d& p, double horizon) const;

  // Samples t at spatial_sample_times(t, max_step_m) (sim/spatial_sampling.hpp): the path
  // between consecutive samples is at most max_step_m long, so every point of the path is
  // within max_step_m / 2 of a sample and a wall thicker than max_step_m cannot slip between
  // samples. A sample collides when its clearance is below robot_radius (the body overlaps an
  // occupied box or the floor) or it lies outside the map.
  CollisionReport check(const Trajectory& t, double robot_radius, double max_step_m = 0.05) const;

  // The same for a polyline (e.g. the flown samples of a simulation): every segment is split
  // into pieces no longer than max_step_m. `times` gives t_first (same length as `points`), or
  // is empty and t_first is the index of the first colliding point or segment start.
  CollisionReport check_path(const std::vector<Eigen::Vector3d>& points,
                             const std::vector<double>& times, double robot_radius,
                             double max_step_m = 0.05) const;

 private:
  struct Accumulator;
  double obstacle_clearance(const Eigen::Vector3d& p, double horizon) const;
  VoxelMap map_;
  std::vector<float> centre_distance_m_;  // cell centre to nearest occupied centre, m
  double cap_m_ = 0;                      // map diagonal
  bool floor_is_obstacle_ = true;
};

}  // namespace mpb

#pragma once
// An obstacle-aware estimate of how far the goal region is, for the heuristics of the
// kinodynamic searches (MPL, Dispersion). Their free-space bounds (distance / v_max) ignore
// walls, so in a maze A* fills every corridor inside the ellipse f < C*; a distance that goes
// around the walls lets it head down the right corridor.
//
// Built once per plan: the inflated map is coarsened into cubes of `cell` metres (a cube is
// free when any of its map cells is free, so the coarse free space contains the fine one), and a
// 26-connected Dijkstra runs from the cubes that touch the goal ball, with step costs the
// centre-to-centre distances (1, sqrt 2, sqrt 3 cubes). Two properties follow:
// - every point that a collision-free path joins to the goal region lies in a reached cube
//   (consecutive map cells of a path lie in equal or neighbouring cubes), so a point whose cube
//   is unreached cannot reach the goal: a search may drop it;
// - the value approximates the free-space geodesic distance to the goal ball to within about a
//   cube: it is a heuristic, not a proven lower bound (26-connected steps overestimate Euclidean
//   distance by up to 8 % in some directions; the cube of a point is a cube, not the point).
// On a default 20 x 10 x 5 m map at 0.1 m, 0.3 m cubes give 40,000 cells: about 2 ms.
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

class GoalDistance {
 public:
  // `cell` >= map.resolution(); it is rounded to a whole number of map cells.
  GoalDistance(const VoxelMap& map, const Eigen::Vector3d& goal, double goal_radius, double cell);

  // Metres from p's cube to the goal ball along free cubes; +infinity when p's cube cannot
  // reach it (or p is outside the map).
  double operator()(const Eigen::Vector3d& p) const;
  bool reachable(const Eigen::Vector3d& p) const {
    return (*this)(p) < std::numeric_limits<double>::infinity();
  }

  double cell() const { return cell_; }
  int64_t cube_count() const { return static_cast<int64_t>(distance_.size()); }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent_ = Eigen::Vector3d::Zero();  // the map's size: the last cubes overhang
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();    // cubes per axis
  double cell_ = 0;
  std::vector<float> distance_;  // in cubes; +inf where unreached
};

}  // namespace mpb

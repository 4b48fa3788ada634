#pragma once
// Where the sampling front-ends (RRT*, SST) draw a share of their position samples: the states
// through which a path from start to goal could be at most `factor` times the shortest one,
//   { p : D_start(p) + D_goal(p) <= factor * D_goal(start) },
// with D the obstacle-aware distances of GoalDistance (to the start cube and to the goal ball).
// It is the informed set of Informed RRT* (Gammell et al. 2014) with the straight-line distance
// replaced by the geodesic one: in free space it is the familiar prolate ellipsoid, in a maze it
// is the corridors of the short routes, where an ellipsoid would cover the whole maze. Samples
// outside it are wasted on regions no short path visits; uniform samples (the rest of the share)
// keep the planners probabilistically complete, as the field is an estimate, not a bound.
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "mpbench/frontend/goal_distance.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

class GeodesicInformedSet {
 public:
  // m; cube size of the distance fields the sampling front-ends use (MPL's tuned field cube).
  static constexpr double kCell = 0.37;

  GeodesicInformedSet(const VoxelMap& map, const Eigen::Vector3d& start,
                      const Eigen::Vector3d& goal, double goal_radius, double cell, double factor);

  bool contains(const Eigen::Vector3d& p) const { return to_start_(p) + to_goal_(p) <= budget_; }
  // A point of the set from `uniform01` draws (rejection from the map's box); nothing when
  // `tries` draws all missed (the set is empty or tiny).
  template <typename Uniform01>
  std::optional<Eigen::Vector3d> sample(Uniform01&& uniform01, int tries = 64) const {
    for (int k = 0; k < tries; ++k) {
      const Eigen::Vector3d u(uniform01(), uniform01(), uniform01());
      const Eigen::Vector3d p = lo_ + u.cwiseProduct(hi_ - lo_);
      if (contains(p)) return p;
    }
    return std::nullopt;
  }
  bool empty() const { return !(budget_ < std::numeric_limits<double>::infinity()); }

 private:
  GoalDistance to_start_, to_goal_;
  double budget_ = 0;  // m; factor * D_goal(start), plus one cube of slack for each field
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();  // the map's box
};

}  // namespace mpb

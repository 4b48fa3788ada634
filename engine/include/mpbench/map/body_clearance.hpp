#pragma once
// The robot's body against the un-inflated map: a ball of `radius` that must stay clear of every
// occupied cell, each cell taken as a solid box (the conservative reading of a voxel, as the
// trial's collision check uses). The problem filter keeps start and goal clear; the corridor
// keeps every polytope clear (corridor/box_clearance.hpp).
#include <Eigen/Core>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

// What the body keeps from each face of the map box: `lo` for the faces through the origin (x,
// y, z: the floor is lo.z()), `hi` for the far ones; 0 where the face is not an obstacle. The
// trials treat the floor alone as one (docs/maps.md, "Keeping the body off the floor").
struct FaceMargins {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();

  static FaceMargins floor(double m) { return {Eigen::Vector3d(0, 0, m), Eigen::Vector3d::Zero()}; }
  static FaceMargins every(double m) {
    return {Eigen::Vector3d::Constant(m), Eigen::Vector3d::Constant(m)};
  }
  bool any() const { return (lo.array() > 0).any() || (hi.array() > 0).any(); }
  // True when p keeps at least each face's margin from it (and lies inside the box).
  bool kept_by(const VoxelMap& map, const Eigen::Vector3d& p) const;
};

struct BodyClearance {
  BodyClearance() = default;
  BodyClearance(const VoxelMap* obstacles_, double radius_, const FaceMargins& faces_ = {})
      : obstacles(obstacles_), radius(radius_), faces(faces_) {}

  const VoxelMap* obstacles = nullptr;  // the un-inflated map; none: no body check
  double radius = 0;                    // m
  // The faces that are obstacles, each with what start and goal keep from it when that is more
  // than `radius` (the trials: the floor, by the planning inflation, so that the inflated floor
  // never blocks a start or a goal). Polytopes keep radius + margin from these faces.
  FaceMargins faces;
};

// Distance from p to the nearest face of the map box (0 on or outside it).
double face_distance(const VoxelMap& map, const Eigen::Vector3d& p);

// Distance from p to the nearest occupied cell box of `obstacles` when it is below `horizon`;
// otherwise `horizon`. 0 outside the map. Visits the cells within `horizon` of p.
double point_clearance(const VoxelMap& obstacles, const Eigen::Vector3d& p, double horizon);

// The planning map of a body that must keep off some faces of the map box: map.inflated(radius)
// with each face whose margin is > 0 taken as an obstacle grown by that margin, as if a layer of
// occupied cells lay just outside it: a cell i (counted from that face) becomes occupied when
// (i + 1) res <= margin, the distance from its centre to the outside cell's. Every point of a
// free cell is then more than margin - res from that face (at least the margin when it is a whole
// number of cells, as the trials' 0.3 m at 0.1 m is). The plain inflation keeps nothing, and on
// obstacle maps paths skimmed the floor (docs/maps.md, "Keeping the body off the floor").
VoxelMap inflated_with_faces(const VoxelMap& map, double radius, const FaceMargins& faces);

}  // namespace mpb

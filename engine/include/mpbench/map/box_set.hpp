#pragma once
// Solid axis-aligned boxes, e.g. the occupied leaves of an OctoMap, each at its own size. A
// planning cell is occupied iff it overlaps an occupied box with positive volume, so a leaf
// larger than a cell fills every cell it covers and a leaf smaller than a cell still occupies
// the cell it lies in. The set may sit in the environment rotated about z (a yawed crop):
// p_env = R_z(yaw) p + translation.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct BoxSet {
  std::vector<Eigen::AlignedBox3d> occupied;  // in the set's own frame
  // Space the source knows to be free (an octree's free leaves); space in neither list is
  // unknown. Only consulted when unknown_is_occupied.
  std::vector<Eigen::AlignedBox3d> known_free;
  bool unknown_is_occupied = false;
  double yaw = 0;  // rad, about z
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  // The pose composed with a further rigid motion about z: p' = R_z(yaw) p + translation.
  BoxSet moved(double yaw, const Eigen::Vector3d& translation) const;
};

// The boxes that reach into `box` (given in the environment frame), pose kept: what a crop
// needs, so a crop of a large octree does not carry every leaf.
BoxSet boxes_within(const BoxSet& set, const Eigen::AlignedBox3d& box);

// dims = ceil(size / resolution) from `origin` (the Environment convention). Each box visits
// only the cells of its bounding box in the environment frame.
VoxelMap rasterize_boxes(const BoxSet& set, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& size, double resolution);

}  // namespace mpb

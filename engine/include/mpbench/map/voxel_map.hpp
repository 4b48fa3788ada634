#pragma once
// A dense 3-D occupancy grid: the one map representation every front-end, the corridor builder
// and the collision checks share (paper, section IV-A). Cell (x, y, z) has linear index
// x + nx * (y + ny * z) and covers [origin + i * res, origin + (i + 1) * res).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/limits.hpp"
#include "mpbench/map/map_record.hpp"

namespace mpb {

// No grid holds more cells than this, whatever the admission limits say (the .mpmap format's
// bound too); the constructor throws std::length_error beyond it rather than allocate.
inline constexpr uint64_t kMaxVoxelMapCells = uint64_t{1} << 32;

class VoxelMap {
 public:
  VoxelMap() = default;
  // Throws std::invalid_argument (bad resolution or dims) or std::length_error (more than
  // kMaxVoxelMapCells): admit the grid first (admit_grid, admit_box in core/limits.hpp).
  VoxelMap(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& dims);
  // dims = grid_dims(size, resolution): ceil(size / resolution) per axis (at least 1).
  static VoxelMap covering(const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                           double resolution);

  const Eigen::Vector3d& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  Eigen::Vector3d size() const { return dims_.cast<double>() * resolution_; }
  Eigen::Vector3d max_corner() const { return origin_ + size(); }
  size_t cell_count() const { return occupancy_.size(); }
  size_t occupied_count() const;

  bool in_bounds(const Eigen::Vector3i& i) const {
    return (i.array() >= 0).all() && (i.array() < dims_.array()).all();
  }
  bool contains(const Eigen::Vector3d& p) const;             // inside the box [origin, max_corner)
  Eigen::Vector3i to_index(const Eigen::Vector3d& p) const;  // floor((p - origin) / res)
  Eigen::Vector3d to_center(const Eigen::Vector3i& i) const {
    return origin_ + (i.cast<double>().array() + 0.5).matrix() * resolution_;
  }
  size_t linear(const Eigen::Vector3i& i) const {
    return static_cast<size_t>(i.x()) +
           static_cast<size_t>(dims_.x()) *
               (static_cast<size_t>(i.y()) + static_cast<size_t>(dims_.y()) * i.z());
  }
  Eigen::Vector3i unlinear(size_t k) const;

  // Cell queries; the cell must be in bounds.
  bool occupied(const Eigen::Vector3i& i) const { return occupancy_[linear(i)] != 0; }
  bool occupied(size_t k) const { return occupancy_[k] != 0; }
  void set_occupied(const Eigen::Vector3i& i, bool value = true) {
    occupancy_[linear(i)] = value ? 1 : 0;
  }
  void set_occupied(size_t k, bool value = true) { occupancy_[k] = value ? 1 : 0; }

  // Point queries for planning: a point outside the map is not flyable, so it counts as blocked.
  bool blocked(const Eigen::Vector3d& p) const;
  bool free(const Eigen::Vector3d& p) const { return !blocked(p); }
  // True when every cell the segment a-b passes through is in the map and free (exact voxel
  // traversal, Amanatides and Woo 1987, so no thin wall is skipped).
  bool segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // Every cell whose centre lies within `radius` of an occupied cell's centre becomes occupied.
  // Uses the exact Euclidean distance transform, so it costs O(cells), whatever the radius.
  VoxelMap inflated(double radius) const;

  const std::vector<uint8_t>& occupancy() const { return occupancy_; }
  std::vector<uint8_t>& occupancy() { return occupancy_; }

  MapRecord record;  // where the map came from (kind, parameters, seed, fixed problem)

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.1;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<uint8_t> occupancy_;
};

}  // namespace mpb

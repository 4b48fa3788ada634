#include "mpbench/map/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mpbench/map/distance_transform.hpp"

namespace mpb {

VoxelMap::VoxelMap(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& dims)
    : origin_(origin), resolution_(resolution), dims_(dims) {
  if (!(resolution > 0) || (dims.array() < 0).any())
    throw std::invalid_argument("VoxelMap: resolution must be positive and dims non-negative");
  occupancy_.assign(static_cast<size_t>(dims.x()) * dims.y() * dims.z(), 0);
}

VoxelMap VoxelMap::covering(const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                            double resolution) {
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a)
    // The small tolerance keeps 20 m / 0.1 m at 200 cells despite rounding in the division.
    dims[a] = std::max(1, static_cast<int>(std::ceil(size[a] / resolution - 1e-9)));
  return VoxelMap(origin, resolution, dims);
}

size_t VoxelMap::occupied_count() const {
  return static_cast<size_t>(std::count_if(occupancy_.begin(), occupancy_.end(),
                                           [](uint8_t c) { return c != 0; }));
}

bool VoxelMap::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d hi = max_corner();
  return (p.array() >= origin_.array()).all() && (p.array() < hi.array()).all();
}

Eigen::Vector3i VoxelMap::to_index(const Eigen::Vector3d& p) const {
  return ((p - origin_) / resolution_).array().floor().cast<int>();
}

Eigen::Vector3i VoxelMap::unlinear(size_t k) const {
  const size_t nx = static_cast<size_t>(dims_.x()), ny = static_cast<size_t>(dims_.y());
  return {static_cast<int>(k % nx), static_cast<int>((k / nx) % ny),
          static_cast<int>(k / (nx * ny))};
}

bool VoxelMap::blocked(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return true;
  const Eigen::Vector3i i = to_index(p);
  return !in_bounds(i) || occupied(i);
}

bool VoxelMap::segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (blocked(a) || blocked(b)) return false;
  Eigen::Vector3i cell = to_index(a);
  const Eigen::Vector3i last = to_index(b);
  const Eigen::Vector3d dir = b - a;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (dir[k] > 0) {
      step[k] = 1;
      t_max[k] = (origin_[k] + (cell[k] + 1) * resolution_ - a[k]) / dir[k];
      t_delta[k] = resolution_ / dir[k];
    } else if (dir[k] < 0) {
      step[k] = -1;
      t_max[k] = (origin_[k] + cell[k] * resolution_ - a[k]) / dir[k];
      t_delta[k] = -resolution_ / dir[k];
    } else {
      step[k] = 0;
      t_max[k] = kInf;
      t_delta[k] = kInf;
    }
  }
  // Walk cell by cell; the number of steps is bounded by the Manhattan distance in cells.
  const int max_steps = (last - cell).cwiseAbs().sum() + 3;
  for (int n = 0; n < max_steps && cell != last; ++n) {
    int k = 0;
    if (t_max[1] < t_max[k]) k = 1;
    if (t_max[2] < t_max[k]) k = 2;
    if (t_max[k] > 1.0) break;
    cell[k] += step[k];
    t_max[k] += t_delta[k];
    if (!in_bounds(cell) || occupied(cell)) return false;
  }
  return true;
}

VoxelMap VoxelMap::inflated(double radius) const {
  VoxelMap out = *this;
  if (radius <= 0 || occupancy_.empty()) return out;
  const std::vector<double> d2 = squared_distance_transform(occupancy_, dims_);
  const double r_cells = radius / resolution_;
  const double limit = r_cells * r_cells * (1 + 1e-12);
  for (size_t k = 0; k < d2.size(); ++k)
    if (d2[k] <= limit) out.occupancy_[k] = 1;
  return out;
}

}  // namespace mpb

#pragma once
// Hand-made maps and grid paths for the corridor and back-end tests, so they do not depend on
// the generators or front-ends being finished.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <queue>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/rng.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb::test {

struct PlanningMap {
  VoxelMap raw;
  VoxelMap inflated;  // 0.3 m, as the paper
};

// Calls f(cell index) for every cell whose centre is in [lo, hi] (clipped to the map).
template <typename F>
void for_cells_in_box(const VoxelMap& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                      F&& f) {
  const Eigen::Vector3i top = map.dims() - Eigen::Vector3i::Ones();
  const Eigen::Vector3i i0 = map.to_index(lo).cwiseMax(0).cwiseMin(top);
  const Eigen::Vector3i i1 = map.to_index(hi).cwiseMax(0).cwiseMin(top);
  for (int z = i0.z(); z <= i1.z(); ++z)
    for (int y = i0.y(); y <= i1.y(); ++y)
      for (int x = i0.x(); x <= i1.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        const Eigen::Vector3d c = map.to_center(i);
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) f(i);
      }
}

inline void fill_box(VoxelMap& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for_cells_in_box(map, lo, hi, [&](const Eigen::Vector3i& i) { map.set_occupied(i); });
}

// Random boxes and vertical cylinders ("obstacle-like").
inline PlanningMap obstacle_map(uint64_t seed, const Eigen::Vector3d& size, int obstacles) {
  Rng rng(seed);
  PlanningMap m;
  m.raw = VoxelMap::covering(Eigen::Vector3d::Zero(), size, 0.1);
  for (int k = 0; k < obstacles; ++k) {
    const Eigen::Vector3d c = rng.uniform_in_box(Eigen::Vector3d::Zero(), size);
    if (rng.bernoulli(0.5)) {
      const Eigen::Vector3d half(rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8),
                                 rng.uniform(0.3, 1.5));
      fill_box(m.raw, c - half, c + half);
    } else {
      const double r = rng.uniform(0.2, 0.5);
      const Eigen::Vector3d lo(c.x() - r, c.y() - r, 0), hi(c.x() + r, c.y() + r, size.z());
      for_cells_in_box(m.raw, lo, hi, [&](const Eigen::Vector3i& i) {
        if ((m.raw.to_center(i).head<2>() - c.head<2>()).norm() <= r) m.raw.set_occupied(i);
      });
    }
  }
  m.inflated = m.raw.inflated(0.3);
  return m;
}

// Parallel walls across x, each with one random door ("maze-like").
inline PlanningMap maze_map(uint64_t seed, const Eigen::Vector3d& size, int walls) {
  Rng rng(seed);
  PlanningMap m;
  m.raw = VoxelMap::covering(Eigen::Vector3d::Zero(), size, 0.1);
  for (int w = 1; w <= walls; ++w) {
    const double x = size.x() * w / (walls + 1);
    fill_box(m.raw, {x - 0.1, 0, 0}, {x + 0.1, size.y(), size.z()});
    const double y = rng.uniform(1.0, size.y() - 1.0), z = rng.uniform(1.0, size.z() - 1.0);
    for_cells_in_box(m.raw, {x - 0.19, y - 0.59, z - 0.59}, {x + 0.19, y + 0.59, z + 0.59},
                     [&](const Eigen::Vector3i& i) { m.raw.set_occupied(i, false); });
  }
  m.inflated = m.raw.inflated(0.3);
  return m;
}

// 26-connected A* between cell centres on `map`; start and goal are snapped to their cells.
inline std::optional<std::vector<Eigen::Vector3d>> grid_path(const VoxelMap& map,
                                                             const Eigen::Vector3d& start,
                                                             const Eigen::Vector3d& goal) {
  if (map.blocked(start) || map.blocked(goal)) return std::nullopt;
  const size_t n = map.cell_count();
  const Eigen::Vector3i gi = map.to_index(goal);
  const size_t s = map.linear(map.to_index(start)), g = map.linear(gi);
  std::vector<double> cost(n, INFINITY);
  std::vector<int64_t> parent(n, -1);
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto h = [&](const Eigen::Vector3i& i) { return (i - gi).cast<double>().norm(); };
  cost[s] = 0;
  open.push({h(map.unlinear(s)), s});
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (k == g) break;
    const Eigen::Vector3i i = map.unlinear(k);
    if (f > cost[k] + h(i) + 1e-9) continue;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i j = i + Eigen::Vector3i(dx, dy, dz);
          if ((dx == 0 && dy == 0 && dz == 0) || !map.in_bounds(j) || map.occupied(j)) continue;
          const size_t kj = map.linear(j);
          const double c = cost[k] + std::sqrt(double(dx * dx + dy * dy + dz * dz));
          if (c < cost[kj]) {
            cost[kj] = c;
            parent[kj] = static_cast<int64_t>(k);
            open.push({c + h(j), kj});
          }
        }
  }
  if (parent[g] < 0 && g != s) return std::nullopt;
  std::vector<Eigen::Vector3d> path;
  for (int64_t k = static_cast<int64_t>(g); k >= 0; k = parent[static_cast<size_t>(k)])
    path.push_back(map.to_center(map.unlinear(static_cast<size_t>(k))));
  std::reverse(path.begin(), path.end());
  return path;
}

// A free point of `map` drawn uniformly (rejection sampling).
inline Eigen::Vector3d random_free_point(const VoxelMap& map, Rng& rng) {
  for (;;) {
    const Eigen::Vector3d p =
        rng.uniform_in_box(map.origin(), map.max_corner() - Eigen::Vector3d::Constant(1e-6));
    if (map.free(p)) return map.to_center(map.to_index(p));
  }
}

}  // namespace mpb::test

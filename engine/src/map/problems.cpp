#include "mpbench/map/problems.hpp"

#include <algorithm>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

// Visits the in-bounds 26-neighbours of cell (x, y, z) with linear index k.
template <typename F>
void for_each_neighbour(const Eigen::Vector3i& dims, const Eigen::Vector3i& c, F&& f) {
  for (int dz = -1; dz <= 1; ++dz) {
    const int z = c.z() + dz;
    if (z < 0 || z >= dims.z()) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = c.y() + dy;
      if (y < 0 || y >= dims.y()) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x() + dx;
        if (x < 0 || x >= dims.x() || (dx == 0 && dy == 0 && dz == 0)) continue;
        f(static_cast<size_t>(x) +
          static_cast<size_t>(dims.x()) *
              (static_cast<size_t>(y) + static_cast<size_t>(dims.y()) * z));
      }
    }
  }
}

}  // namespace

bool connected(const VoxelMap& inflated, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (inflated.blocked(a) || inflated.blocked(b)) return false;
  const size_t start = inflated.linear(inflated.to_index(a));
  const size_t goal = inflated.linear(inflated.to_index(b));
  if (start == goal) return true;
  std::vector<uint8_t> seen(inflated.cell_count(), 0);
  std::vector<size_t> queue{start};
  seen[start] = 1;
  for (size_t head = 0; head < queue.size(); ++head) {
    bool found = false;
    for_each_neighbour(inflated.dims(), inflated.unlinear(queue[head]), [&](size_t n) {
      if (seen[n] || inflated.occupied(n)) return;
      seen[n] = 1;
      if (n == goal) found = true;
      queue.push_back(n);
    });
    if (found) return true;
  }
  return false;
}

std::vector<int32_t> free_components(const VoxelMap& inflated) {
  // Two-pass labelling with union-find (one pass over the grid, no queue): each free cell is
  // joined to its 13 already-visited 26-neighbours; the smaller index becomes the root, so a
  // component's root is its lowest linear index. parent < 0 marks an occupied cell.
  const Eigen::Vector3i& d = inflated.dims();
  const size_t nx = static_cast<size_t>(d.x()), ny = static_cast<size_t>(d.y());
  const size_t n = inflated.cell_count();
  std::vector<int32_t> parent(n);
  auto find = [&](int32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto unite = [&](int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent[b] = a;
    else if (b < a)
      parent[a] = b;
  };
  size_t k = 0;
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x, ++k) {
        if (inflated.occupied(k)) {
          parent[k] = -1;
          continue;
        }
        parent[k] = static_cast<int32_t>(k);
        // The neighbours that come earlier in linear order: the 9 of the plane below, the 3 of
        // the row behind, and the one to the left.
        for (int dz = -1; dz <= 0; ++dz) {
          if (z + dz < 0) continue;
          for (int dy = -1; dy <= (dz < 0 ? 1 : 0); ++dy) {
            if (y + dy < 0 || y + dy >= d.y()) continue;
            for (int dx = -1; dx <= ((dz < 0 || dy < 0) ? 1 : -1); ++dx) {
              if (x + dx < 0 || x + dx >= d.x()) continue;
              const size_t m =
                  static_cast<size_t>(x + dx) +
                  nx * (static_cast<size_t>(y + dy) + ny * static_cast<size_t>(z + dz));
              if (parent[m] >= 0) unite(static_cast<int32_t>(k), static_cast<int32_t>(m));
            }
          }
        }
      }
  // Second pass: roots get labels 0, 1, ... in order of first appearance (= lowest index).
  std::vector<int32_t> label(n, -1);
  int32_t next = 0;
  for (size_t c = 0; c < n; ++c) {
    if (parent[c] < 0) continue;
    const int32_t root = find(static_cast<int32_t>(c));
    label[c] = root == static_cast<int32_t>(c) ? next++ : label[root];
  }
  return label;
}

std::vector<Problem> sample_problems(const VoxelMap& inflated, const MapRecord& record, int count,
                                     uint64_t seed, double min_distance) {
  std::vector<Problem> out;
  if (count <= 0 || inflated.cell_count() == 0) return out;
  if (record.fixed_problem &&
      connected(inflated, record.fixed_problem->start, record.fixed_problem->goal))
    out.push_back(*record.fixed_problem);
  if (static_cast<int>(out.size()) >= count) return out;

  const std::vector<int32_t> label = free_components(inflated);
  auto label_at = [&](const Eigen::Vector3d& p) -> int32_t {
    if (inflated.blocked(p)) return -1;
    return label[inflated.linear(inflated.to_index(p))];
  };
  Rng rng(seed);
  const Eigen::Vector3d lo = inflated.origin(), hi = inflated.max_corner();
  const int64_t attempts = int64_t{count} * kProblemAttemptsPerProblem;
  for (int64_t n = 0; n < attempts && static_cast<int>(out.size()) < count; ++n) {
    // Both points are always drawn, so each attempt consumes the same random numbers.
    Problem p{rng.uniform_in_box(lo, hi), rng.uniform_in_box(lo, hi)};
    if ((p.goal - p.start).norm() < min_distance) continue;
    const int32_t ls = label_at(p.start);
    if (ls < 0 || ls != label_at(p.goal)) continue;
    out.push_back(p);
  }
  return out;
}

}  // namespace mpb

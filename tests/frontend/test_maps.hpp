#pragma once
// Small hand-built maps for the front-end tests: random boxes, walls with holes and scattered
// voxels, built straight into a VoxelMap so the tests do not depend on the generators.
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "mpbench/core/rng.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb::test {

enum class MapKind { boxes, walls, noise, pillars };

inline void fill_box(VoxelMap& map, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                     bool value = true) {
  for (int z = std::max(lo.z(), 0); z <= std::min(hi.z(), map.dims().z() - 1); ++z)
    for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), map.dims().y() - 1); ++y)
      for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), map.dims().x() - 1); ++x)
        map.set_occupied(Eigen::Vector3i(x, y, z), value);
}

// A map of `dims` cells at `res` whose obstacles depend only on (kind, seed).
inline VoxelMap random_map(MapKind kind, uint64_t seed, const Eigen::Vector3i& dims,
                           double res = 0.1) {
  VoxelMap map(Eigen::Vector3d::Zero(), res, dims);
  Rng rng(seed);
  auto cell = [&](int axis) { return static_cast<int>(rng.uniform_int(0, dims[axis] - 1)); };
  switch (kind) {
    case MapKind::boxes: {
      const int count = static_cast<int>(rng.uniform_int(10, 40));
      for (int k = 0; k < count; ++k) {
        Eigen::Vector3i lo(cell(0), cell(1), cell(2));
        Eigen::Vector3i ext(static_cast<int>(rng.uniform_int(0, 5)),
                            static_cast<int>(rng.uniform_int(0, 5)),
                            static_cast<int>(rng.uniform_int(0, 5)));
        fill_box(map, lo, lo + ext);
      }
      break;
    }
    case MapKind::walls: {
      // Walls across x with a few rectangular holes, and a couple of floating slabs.
      const int walls = static_cast<int>(rng.uniform_int(2, 5));
      for (int k = 0; k < walls; ++k) {
        const int x = cell(0);
        fill_box(map, {x, 0, 0},
                 {x + static_cast<int>(rng.uniform_int(0, 1)), dims.y() - 1, dims.z() - 1});
        const int holes = static_cast<int>(rng.uniform_int(1, 3));
        for (int h = 0; h < holes; ++h) {
          Eigen::Vector3i lo(x, cell(1), cell(2));
          fill_box(map, lo,
                   lo + Eigen::Vector3i(1, static_cast<int>(rng.uniform_int(1, 4)),
                                        static_cast<int>(rng.uniform_int(1, 4))),
                   false);
        }
      }
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3i lo(cell(0), cell(1), cell(2));
        fill_box(map, lo,
                 lo + Eigen::Vector3i(static_cast<int>(rng.uniform_int(2, 8)),
                                      static_cast<int>(rng.uniform_int(2, 8)), 0));
      }
      break;
    }
    case MapKind::pillars: {
      // Full-height wall pieces in x-y (what the column heuristic sees) and floating boxes
      // under and over which the 3-D path may pass (what it does not).
      const int pieces = static_cast<int>(rng.uniform_int(4, 10));
      for (int k = 0; k < pieces; ++k) {
        const Eigen::Vector3i lo(cell(0), cell(1), 0);
        const bool along_x = rng.bernoulli(0.5);
        const int length = static_cast<int>(rng.uniform_int(3, 20));
        fill_box(map, lo,
                 lo + Eigen::Vector3i(along_x ? length : 1, along_x ? 1 : length, dims.z() - 1));
      }
      for (int k = 0; k < 6; ++k) {
        const Eigen::Vector3i lo(cell(0), cell(1), cell(2));
        fill_box(map, lo,
                 lo + Eigen::Vector3i(static_cast<int>(rng.uniform_int(2, 10)),
                                      static_cast<int>(rng.uniform_int(2, 10)), 1));
      }
      break;
    }
    case MapKind::noise: {
      // Scattered single voxels: every cell has its own forced-neighbour pattern.
      const double p = rng.uniform(0.05, 0.3);
      for (size_t k = 0; k < map.cell_count(); ++k)
        if (rng.bernoulli(p)) map.set_occupied(k);
      break;
    }
  }
  return map;
}

// A uniformly drawn free cell's centre, or nothing after many misses.
inline std::optional<Eigen::Vector3d> random_free_point(const VoxelMap& map, Rng& rng) {
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const Eigen::Vector3i c(static_cast<int>(rng.uniform_int(0, map.dims().x() - 1)),
                            static_cast<int>(rng.uniform_int(0, map.dims().y() - 1)),
                            static_cast<int>(rng.uniform_int(0, map.dims().z() - 1)));
    if (!map.occupied(c)) return map.to_center(c);
  }
  return std::nullopt;
}

}  // namespace mpb::test

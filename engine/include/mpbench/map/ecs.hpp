#pragma once
// Environment Complexity Signature (paper, section III-B): (density, clutter, structure).
#include <cstddef>

#include <nlohmann/json.hpp>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct Ecs {
  double density = 0;    // occupied cells / all cells
  double clutter = 0;    // r / (largest free-cell-centre to nearest-occupied-centre distance)
  double structure = 0;  // share of occupied cells with a free face (6-) neighbour
  double radius = 0.2;   // m, the robot radius = grid resolution
  size_t cells = 0;
  size_t occupied = 0;
};

// `grid` is a map rasterised at resolution == radius. Boundary: cells outside the box are
// neither obstacle nor free (see docs/maps.md).
Ecs compute_ecs(const VoxelMap& grid);

nlohmann::json to_json(const Ecs& ecs);

}  // namespace mpb

#pragma once
// The ECS scatter of a big database, binned: maps counted on a regular grid over two ECS
// components (the 2-D scatter) or three (the 3-D view), per map kind, each cell with the means of
// its maps and its smallest map id. Pure: points (db/ecs_scatter.hpp) in, JSON out.
//
// The grid: axis a spans [lo, hi], the smallest and largest finite value of its component over
// all the points (widened to [v - 0.5, v + 0.5] when they are all v), split into bins[a] equal
// bins; a value v falls in bin min(n - 1, floor((v - lo) / (hi - lo) * n)), so bin i is
// [lo + i w, lo + (i + 1) w) with w = (hi - lo) / n and the last bin is closed. Every kind is
// binned on the same grid, so cells of different kinds line up.
#include <optional>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/ecs_scatter.hpp"

namespace mpb::db {

enum class EcsComponent { density, clutter, structure };

std::optional<EcsComponent> parse_ecs_component(std::string_view name);
std::string_view ecs_component_name(EcsComponent c);

struct EcsGrid {
  std::vector<EcsComponent> axes;  // 2 or 3 distinct components
  std::vector<int> bins;           // per axis, >= 1
};

// The scatter's default grids: 24 x 12 over density x clutter (SVG draws its at most 288
// markers per kind quickly: docs/web.md), 12 x 8 x 8 over density x clutter x structure.
EcsGrid default_ecs_grid(size_t axes);

// {"binned": true, "maps_total", "unplaced" (maps without a finite value on an axis),
//  "kinds": {kind: maps}, "grid": {"axes": [...], "bins": [...], "ranges": [[lo, hi]...]},
//  "cells": [{"kind", "index": [i, j(, k)], "count", "id" (smallest), "density", "clutter",
//             "structure", "pairs_total", "pairs_succeeded" (means over the cell's maps)}...]}
// Cells are ordered by kind (by name), then by index (first axis slowest).
nlohmann::json bin_ecs_points(const std::vector<EcsPoint>& maps, const EcsGrid& grid);

}  // namespace mpb::db

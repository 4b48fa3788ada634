#pragma once
// Success against complexity, the paper's argument ("success falls as clutter rises") as
// numbers: for each map kind and each ECS component (density, clutter, structure), the maps
// split into bins of (nearly) equal map counts, and per bin the trials and successes of every
// planner pair and the tasks and front-end successes of every front-end alone
// (GET /api/experiments/{id}/success-by-ecs). The browser draws the rates with their Wilson
// intervals from these counts.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

constexpr int kDefaultEcsBins = 8;

// Bin edges at the type-7 quantiles j / bins (j = 0 .. bins) of `values` (one per map), with
// repeated edges merged: fewer bins when many maps share a value, one bin [v, v] when all do.
// Empty for no values. A value v falls in the bin i with edges[i] <= v < edges[i + 1], the
// last bin closed on the right (ecs_bin).
std::vector<double> quantile_edges(std::vector<double> values, int bins);
size_t ecs_bin(const std::vector<double>& edges, double v);

// {"bins", "components": ["density", "clutter", "structure"], "kinds": [{"map_kind", "maps",
// "components": {"<component>": {"edges", "maps": [per bin], "x": [mean component value of the
// bin's maps], "pairs": [{"frontend", "backend", "trials": [per bin], "successes": [...]}...],
// "frontends": [{"frontend", "tasks": [...], "successes": [...]}...]}}}...], "without_ecs":
// trials whose map has no ECS (not binned)}. Kinds, pairs and front-ends in order of first
// appearance. A front-end's task counts once however many back-ends ran on its path.
nlohmann::json success_by_ecs(Connection& c, int64_t experiment_id, const TrialFilter& f,
                              int bins = kDefaultEcsBins);

}  // namespace mpb::db

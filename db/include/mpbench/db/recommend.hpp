#pragma once
// The per-(map, pair) outcomes behind the planner recommendation (experiment/recommend.hpp),
// aggregated in SQL over every trial of maps that have an ECS.
#include <cstdint>
#include <vector>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/experiment/recommend.hpp"

namespace mpb::db {

// experiment_id 0: trials of every experiment (the shared lab database); otherwise that one's.
std::vector<MapPairOutcome> map_pair_outcomes(Connection& c, int64_t experiment_id);

}  // namespace mpb::db

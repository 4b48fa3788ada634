#pragma once
// Aggregates for the dashboard, computed in SQL over the trials table: the paper's Table I
// (success by map kind and planner) and Table II (performance over successful trials), the
// failure breakdown, and the ECS scatter.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

// The Summary object of docs/api.md. Uses the map_kind/frontend/backend fields of `f`.
// Definitions (tests recompute them from the trials):
//  - success[].frontend_success: mean of frontend_success over the group's trials (a missing
//    value counts as a failure); runs: distinct (map, problem) front-end runs in the group;
//    total_success[b]: mean of success over the group's trials with back-end b.
//  - performance[].frontend_ms: mean over trials whose front-end succeeded;
//    backends[b]: over trials with success, runs = their count, total_ms = mean of
//    frontend_ms + corridor_ms + backend_ms, the other metrics their means (null when runs = 0).
//  - failures: trials without success grouped by (stage, reason, front-end, back-end).
nlohmann::json compute_summary(Connection& c, int64_t experiment_id, const TrialFilter& f);

// {"maps":[{"id","kind","density","clutter","structure","pairs_total","pairs_succeeded"}...]}
// experiment_id 0: every map with an ECS and all trials; otherwise the maps that experiment ran.
nlohmann::json ecs_scatter(Connection& c, int64_t experiment_id);

}  // namespace mpb::db

#pragma once
// The ECS scatter, aggregated in SQL (Tables I and II: db/summary.hpp).
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

// {"maps":[{"id","kind","density","clutter","structure","pairs_total","pairs_succeeded"}...]}
// experiment_id 0: every map with an ECS and all trials; otherwise the maps that experiment ran.
nlohmann::json ecs_scatter(Connection& c, int64_t experiment_id);

// Changes whenever a map or an ECS row is added or removed (for response caches).
std::string maps_version(Connection& c);
// results_version and maps_version together: for answers built from both (ECS scatter,
// recommendations).
std::string results_and_maps_version(Connection& c);

}  // namespace mpb::db

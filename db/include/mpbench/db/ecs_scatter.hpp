#pragma once
// The ECS scatter's per-map points, aggregated from the trials (Tables I and II:
// db/summary.hpp). Binning them for big databases is db/ecs_bins.hpp.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

// One map on the scatter: its ECS and how many planner pairs ran on it / succeeded at least once.
struct EcsPoint {
  int64_t id = 0;
  std::string kind;
  double density = 0, clutter = 0, structure = 0;
  int64_t pairs_total = 0, pairs_succeeded = 0;
};

struct EcsPointPage {
  std::vector<EcsPoint> maps;         // in map id order
  std::optional<int64_t> next_after;  // set when maps beyond this page exist: pass as `after`
};

// The maps with an ECS and an id above `after`, at most `limit` of them, in id order.
// experiment_id 0: every such map, pairs counted over all trials; otherwise only the maps that
// experiment ran, pairs counted over its trials. Reads only the trials of the page's maps.
EcsPointPage ecs_points(Connection& c, int64_t experiment_id, int64_t after = 0,
                        int64_t limit = std::numeric_limits<int64_t>::max());

// {"id","kind","density","clutter","structure","pairs_total","pairs_succeeded"}
nlohmann::json to_json(const EcsPoint& p);

// Changes whenever a map or an ECS row is added or removed (for response caches).
std::string maps_version(Connection& c);
// results_version and maps_version together: for answers built from both (ECS scatter,
// recommendations).
std::string results_and_maps_version(Connection& c);

}  // namespace mpb::db

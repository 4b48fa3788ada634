// GET /api/recommend: "which planner pair should I fly here?" from the results database — the
// pairs ranked on the maps nearest in ECS space to a stored map or to given ECS values.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app.hpp"
#include "mpbench/db/ecs_scatter.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/recommend.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/recommend.hpp"

namespace mpb::server {

namespace {

// The target ECS: the stored map's, or the three given values (all or none).
Eigen::Vector3d target_of(App& app, const httplib::Request& req) {
  const char* names[3] = {"density", "clutter", "structure"};
  int given = 0;
  for (const char* n : names) given += req.has_param(n) ? 1 : 0;
  if (req.has_param("map_id")) {
    if (given) throw ApiError(ErrorCode::bad_request, "give map_id or the ECS values, not both");
    const int64_t id = query_int(req, "map_id", 0, 1, INT64_MAX);
    auto map = app.db.read([&](db::Connection& c) { return db::get_map(c, id); });
    if (!map) throw ApiError(ErrorCode::not_found, "no map " + std::to_string(id));
    if (!map->ecs)
      throw ApiError(ErrorCode::unprocessable, "map " + std::to_string(id) + " has no ECS");
    return {map->ecs->density, map->ecs->clutter, map->ecs->structure};
  }
  if (given != 3)
    throw ApiError(ErrorCode::bad_request, "give map_id, or all of density, clutter and structure");
  return {query_number(req, "density", 0), query_number(req, "clutter", 0),
          query_number(req, "structure", 0)};
}

// The per-(map, pair) outcomes, aggregated in SQL over every trial (94 ms for 20,000 trials),
// kept until the results or maps change. Every target reuses them: ranking for one map page is
// then a sort over the maps, well under a millisecond.
std::shared_ptr<const std::vector<MapPairOutcome>> outcomes_of(App& app, int64_t experiment) {
  struct Entry {
    std::string version;
    std::shared_ptr<const std::vector<MapPairOutcome>> outcomes;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> entries;  // key: database path + experiment
  const std::string version =
      app.db.read([](db::Connection& c) { return db::results_and_maps_version(c); });
  const std::string key = app.db.path() + "#" + std::to_string(experiment);
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = entries.find(key);
    if (it != entries.end() && it->second.version == version) return it->second.outcomes;
  }
  auto fresh = std::make_shared<const std::vector<MapPairOutcome>>(
      app.db.read([&](db::Connection& c) { return db::map_pair_outcomes(c, experiment); }));
  std::lock_guard<std::mutex> lock(mutex);
  if (entries.size() > 64) entries.clear();  // one per experiment asked about; bounded anyway
  entries[key] = {version, fresh};
  return fresh;
}

}  // namespace

void get_recommendation(App& app, const httplib::Request& req, httplib::Response& res) {
  const Eigen::Vector3d target = target_of(app, req);
  const int k = static_cast<int>(query_int(req, "k", 20, 1, 1000));
  const int64_t experiment = query_int(req, "experiment_id", 0, 0, INT64_MAX);
  if (experiment != 0) {
    const bool found = app.db.read(
        [&](db::Connection& c) { return db::get_experiment(c, experiment).has_value(); });
    if (!found) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(experiment));
  }
  send_json(res, to_json(recommend_pairs(target, *outcomes_of(app, experiment), k), k));
}

}  // namespace mpb::server

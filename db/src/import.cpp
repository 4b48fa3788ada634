#include "mpbench/db/import.hpp"

#include <map>

#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

namespace {

int64_t experiment_for(Connection& c, const std::string& name,
                       std::map<std::string, int64_t>& cache, ImportCounts& counts) {
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  int64_t id = 0;
  if (auto found = find_experiment_id(c, name)) {
    id = *found;
  } else {
    ExperimentRow e;
    e.name = name;
    e.spec = {{"name", name}, {"imported", true}};
    e.status = "done";
    e.started = e.finished = now_iso();
    id = insert_experiment(c, e);
    ++counts.experiments_created;
  }
  cache[name] = id;
  return id;
}

std::optional<int64_t> map_for(Connection& c, const nlohmann::json& line,
                               std::map<std::string, int64_t>& cache, ImportCounts& counts) {
  const std::string uid = map_uid_of(line);
  if (uid.empty()) return std::nullopt;
  if (auto it = cache.find(uid); it != cache.end()) return it->second;
  MapRow m;
  m.uid = uid;
  m.kind = line.value("map_kind", "");
  if (auto p = line.find("map_params"); p != line.end() && p->is_object()) m.params = *p;
  if (auto s = line.find("map_seed"); s != line.end() && s->is_number_integer())
    m.seed = s->get<int64_t>();
  if (auto e = line.find("ecs"); e != line.end() && e->is_object()) {
    auto num = [&](const char* k) {
      auto v = e->find(k);
      return v != e->end() && v->is_number() ? v->get<double>() : 0.0;
    };
    m.ecs = EcsRow{num("density"),
                   num("clutter"),
                   num("structure"),
                   e->contains("radius") ? num("radius") : 0.2,
                   0,
                   0};
  }
  const bool existed = find_map_id(c, uid).has_value();
  const int64_t id = upsert_map(c, m);
  if (!existed) ++counts.maps_created;
  cache[uid] = id;
  return id;
}

}  // namespace

ImportCounts import_lines(Connection& c, const std::vector<nlohmann::json>& lines,
                          const std::string& default_name) {
  ImportCounts counts;
  std::map<std::string, int64_t> experiments, maps;
  std::map<int64_t, int64_t> added_per_experiment;
  for (const auto& line : lines) {
    ++counts.lines;
    std::string name = default_name;
    if (auto it = line.find("experiment"); it != line.end() && it->is_string())
      name = it->get<std::string>();
    const int64_t experiment_id = experiment_for(c, name, experiments, counts);
    const auto map_id = map_for(c, line, maps, counts);
    if (insert_trial(c, experiment_id, std::nullopt, map_id, line)) {
      ++counts.added;
      ++added_per_experiment[experiment_id];
    } else {
      ++counts.duplicates;
    }
  }
  // An imported experiment's total is what it holds (the spec of a shard run is not known).
  for (const auto& [id, n] : added_per_experiment) {
    auto e = get_experiment(c, id);
    if (e && e->total_trials < e->done_trials) set_total_trials(c, id, e->done_trials);
  }
  return counts;
}

}  // namespace mpb::db

#include "mpbench/db/import.hpp"

#include <algorithm>
#include <cmath>

#include "mpbench/db/compress.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/trial_schema.hpp"
#include "mpbench/experiment/jsonl.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb::db {

ResultImporter::ResultImporter(Connection& c, std::string default_name, bool bulk)
    : c_(c), default_name_(std::move(default_name)), bulk_(bulk), inserter_(c) {
  if (bulk_) drop_trial_indexes(c_);
}

int64_t ResultImporter::experiment_for(const std::string& name) {
  if (auto it = experiments_.find(name); it != experiments_.end()) return it->second;
  int64_t id = 0;
  if (auto found = find_experiment_id(c_, name)) {
    id = *found;
  } else {
    ExperimentRow e;
    e.name = name;
    e.spec = {{"name", name}, {"imported", true}};
    e.status = "done";
    e.started = e.finished = now_iso();
    id = insert_experiment(c_, e);
    ++counts_.experiments_created;
  }
  experiments_[name] = id;
  return id;
}

std::optional<int64_t> ResultImporter::map_for(const TrialRecord& r) {
  if (r.map_uid.empty()) return std::nullopt;
  if (auto it = maps_.find(r.map_uid); it != maps_.end()) return it->second;
  MapRow m;
  m.uid = r.map_uid;
  m.kind = r.map_kind;
  if (r.map_params.is_object()) m.params = r.map_params;
  m.seed = r.map_seed;
  if (r.ecs) {
    m.ecs = EcsRow{r.ecs->density, r.ecs->clutter, r.ecs->structure, 0.2, 0, 0};
    if (r.robot.is_object())  // the ECS grid is the robot radius
      if (auto it = r.robot.find("radius"); it != r.robot.end() && it->is_number())
        m.ecs->radius = it->get<double>();
  }
  // The box and grid the runner made the map at: a generated map's voxels are regenerated
  // from them on first use (stored_maps.hpp), so imported maps show their size at once.
  if (r.map_origin && r.map_size && r.resolution && *r.resolution > 0) {
    m.resolution = *r.resolution;
    for (int k = 0; k < 3; ++k) {
      m.origin[k] = (*r.map_origin)[k];
      m.size[k] = (*r.map_size)[k];
      m.dims[k] = static_cast<int64_t>(std::llround(m.size[k] / m.resolution));
    }
    const auto kinds = generator_kinds();
    if (std::find(kinds.begin(), kinds.end(), m.kind) != kinds.end()) m.encoding = "generator";
  }
  const bool existed = find_map_id(c_, r.map_uid).has_value();
  const int64_t id = upsert_map(c_, m);
  if (!existed) ++counts_.maps_created;
  maps_[r.map_uid] = id;
  return id;
}

Result<std::optional<int64_t>> ResultImporter::add(const TrialLine& line) {
  if (line.artifacts_deflated.is_null()) return add(line.record, line.artifacts);
  auto artifacts = unpack_artifacts(line.artifacts_deflated);
  if (!artifacts) return artifacts.error();
  return add(line.record, *artifacts);
}

std::optional<int64_t> ResultImporter::add(const TrialRecord& r, const nlohmann::json& artifacts) {
  ++counts_.lines;
  const int64_t experiment_id = experiment_for(r.experiment.empty() ? default_name_ : r.experiment);
  const auto map_id = map_for(r);
  auto id = inserter_.insert(experiment_id, std::nullopt, map_id, r);
  if (id) {
    ++counts_.added;
    ++added_per_experiment_[experiment_id];
    if (artifacts.is_object()) {
      put_trajectory(c_, *id, artifacts);
      ++counts_.artifacts;
    }
  } else {
    ++counts_.duplicates;
  }
  return id;
}

ImportCounts ResultImporter::finish() {
  if (bulk_) {
    for (const auto& [id, n] : added_per_experiment_) {  // what the trigger would have counted
      Statement st(c_, "UPDATE experiments SET trial_count = trial_count + ? WHERE id = ?");
      st.bind_all(n, id).run();
    }
    ensure_trial_schema(c_);
    bulk_ = false;
  }
  for (const auto& [id, n] : added_per_experiment_) {
    auto e = get_experiment(c_, id);
    if (e && e->total_trials < e->done_trials) set_total_trials(c_, id, e->done_trials);
  }
  added_per_experiment_.clear();
  return counts_;
}

bool worth_bulk_loading(Connection& c, int64_t incoming) {
  // The largest trial id bounds the rows stored (ids are never reused), read in O(1).
  Statement st(c, "SELECT COALESCE(MAX(seq), 0) FROM sqlite_sequence WHERE name = 'trials'");
  st.step();
  return incoming > 0 && incoming >= st.int64(0);
}

Result<ImportCounts> import_lines(Connection& c, const std::vector<nlohmann::json>& lines,
                                  const std::string& default_name) {
  ResultImporter importer(c, default_name);
  for (size_t i = 0; i < lines.size(); ++i) {
    auto record = trial_record_from_json(lines[i]);
    if (!record)
      return Error{record.error().code,
                   "line " + std::to_string(i + 1) + ": " + record.error().message};
    importer.add(*record);
  }
  return importer.finish();
}

}  // namespace mpb::db

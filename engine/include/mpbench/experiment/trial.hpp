#pragma once
// One trial = (map, problem, front-end, back-end) through the whole pipeline: front-end,
// corridor, back-end, simulator, metrics. A task = (map, problem, front-end) runs the front-end
// once and every back-end on its result, so pairs compare on the same path.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct TaskKey {
  int map_index = 0;
  int problem_index = 0;
  int frontend_index = 0;
  bool operator==(const TaskKey&) const = default;
};
// Every task of the experiment in a fixed order.
std::vector<TaskKey> expand_tasks(const ExperimentSpec& spec);
// Trial seed: depends on (spec.seed, map, problem, front-end) only.
uint64_t trial_seed(const ExperimentSpec& spec, const TaskKey& key);

// Compact samples for the viewers (stored in the DB, not in the JSONL lines).
struct TrialArtifacts {
  std::vector<Eigen::Vector3d> frontend_path;
  std::vector<std::pair<Eigen::MatrixX3d, Eigen::VectorXd>> polytopes;
  nlohmann::json trajectory = nlohmann::json::array();  // [[t, px,py,pz, vx,vy,vz, thrust], ...]
  nlohmann::json flown = nlohmann::json::array();       // [[t, px,py,pz], ...]
};

// The result line (one JSON object per trial; docs/experiments.md lists every key):
//   experiment, task_index, backend_index, map_index, map_uid (string content id of the map,
//   identical in every shard and run), map_kind, map_params, map_seed, ecs{density, clutter,
//   structure}, problem_index, start, goal, frontend, backend, seed, frontend_success,
//   frontend_reason, frontend_ms, frontend_length_m, frontend_expansions, frontend_duration_s,
//   corridor_ms, polytopes, backend_success, backend_reason, backend_ms, backend_iterations,
//   backend_cost, backend_violation, success, collision, failure_stage ("" | map | problem |
//   frontend | corridor | backend | collision | limits), failure_reason, duration_s, jerk_integral,
//   tracking_error_m, rpm3_mean, max_speed, max_thrust, min_clearance_m.
// Metrics of a stage that did not run are null.
struct TrialResult {
  nlohmann::json line;  // the result line
  TrialArtifacts artifacts;
};

// Runs one task: the front-end once, then every back-end of the spec. Never throws: failures of
// any stage are recorded in the lines.
std::vector<TrialResult> run_task(const ExperimentSpec& spec, const MapInstance& map,
                                  const TaskKey& key);

nlohmann::json artifacts_to_json(const TrialArtifacts& artifacts);

// Fields whose values depend on wall-clock timing; determinism checks ignore them.
const std::vector<std::string>& timing_fields();

}  // namespace mpb

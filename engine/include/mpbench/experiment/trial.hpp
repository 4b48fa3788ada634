#pragma once
// One trial = (map, problem, front-end, back-end) through the whole pipeline: front-end,
// corridor, back-end, simulator, metrics. A task = (map, problem, front-end) runs the front-end
// once and every back-end on its result, so pairs compare on the same path.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

// A map of an experiment, ready to plan on.
struct MapInstance {
  int index = 0;
  std::string id;          // stable content id: kind-seed-hash, the same in every shard
  MapRecord record;
  VoxelMap planning;       // at spec.resolution, un-inflated (collision checks)
  VoxelMap inflated;       // planning inflated by spec.inflation (front-ends, corridors)
  Ecs ecs;
  std::vector<Problem> problems;  // feasibility-filtered, spec.problems_per_map of them
};

// Deterministic in (spec, index) alone.
Result<MapInstance> prepare_map(const ExperimentSpec& spec, int map_index);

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

struct TrialResult {
  nlohmann::json line;       // the result line: every metric (docs/experiments.md)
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

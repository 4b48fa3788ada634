#pragma once
// One trial = (map, problem, front-end, back-end) through the whole pipeline: front-end,
// corridor, back-end, simulator, metrics. A task = (map, problem, front-end) runs the front-end
// once and every back-end on its result, so pairs compare on the same path.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/trial_record.hpp"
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

// Compact samples for the viewers (stored in the DB beside the trial).
struct TrialArtifacts {
  std::vector<Eigen::Vector3d> frontend_path;
  std::vector<std::pair<Eigen::MatrixX3d, Eigen::VectorXd>> polytopes;
  nlohmann::json trajectory = nlohmann::json::array();  // [[t, px,py,pz, vx,vy,vz, thrust], ...]
  nlohmann::json flown = nlohmann::json::array();       // [[t, px,py,pz], ...]
};

// One trial's outcome: the typed record (trial_record.hpp; to_json gives the result line) and the
// samples the viewers draw.
struct TrialResult {
  TrialRecord record;
  TrialArtifacts artifacts;
};

// The trial pipeline, the one function `mpbench plan`, `mpbench run` and the server's job
// queue all call: the front-end once on problem `key.problem_index` of `map`, then every
// back-end of the spec on its path (a trial per back-end, so pairs compare on the same path),
// each trajectory checked for collisions and limits and flown in the simulator. `seed` is
// given to both planners; by default trial_seed(spec, key). Never throws: a failure of any
// stage is recorded in the records.
std::vector<TrialResult> run_trial(const ExperimentSpec& spec, const MapInstance& map,
                                   const TaskKey& key, std::optional<uint64_t> seed = {});

nlohmann::json artifacts_to_json(const TrialArtifacts& artifacts);

}  // namespace mpb

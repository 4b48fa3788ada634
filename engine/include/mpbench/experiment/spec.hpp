#pragma once
// An experiment: map sets x problems x planner pairs, as a JSON spec (docs/experiments.md).
//   {"name":"smoke","seed":1,
//    "maps":[{"kind":"maze","count":5,"params":{"p":[0.1,0.5]}},{"kind":"obstacle","count":5},
//            {"kind":"file","files":["lab.mpmap"]},{"kind":"db","ids":[12,13]},
//            {"kind":"real","source":"forest.las","count":600,"size":[20,10,5]}],
//    "problems_per_map":1,"frontends":["jps","rrtstar"],"backends":["gcopter","altro"],
//    "threads":2}
// A generator parameter given as [lo, hi] is drawn uniformly per map; a scalar is fixed.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/core/robot.hpp"
#include "mpbench/experiment/real_map_set.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/sim/simulator.hpp"

namespace mpb {

struct MapSetSpec {
  // "maze", "obstacle", "file" (stored .mpmap files), "db" (see below) or "real" (crops of a
  // scan, real_map_set.hpp)
  std::string kind;
  int count = 0;     // generated maps; for "file" and "db" the number of files or ids
  nlohmann::json params = nlohmann::json::object();  // name -> value or [lo, hi]
  std::vector<std::string> files;                    // kind == "file"
  // kind == "db": ids of maps in a results database. The engine does not read databases: the
  // host that runs the experiment (the server, `mpbench run --db`) passes a StoredMapLoader.
  std::vector<int64_t> ids;
  RealSetSpec real;  // kind == "real"
};

struct ExperimentSpec {
  std::string name = "experiment";
  uint64_t seed = 1;
  std::vector<MapSetSpec> maps;
  int problems_per_map = 1;
  std::vector<std::string> frontends;
  std::vector<std::string> backends;
  nlohmann::json frontend_params = nlohmann::json::object();  // planner name -> params object
  nlohmann::json backend_params = nlohmann::json::object();
  RobotLimits robot;
  double resolution = 0.1;             // m, planning grid (paper: half the robot radius)
  double inflation = 0.3;              // m (paper)
  double goal_threshold = 1.0;         // m (paper)
  double min_problem_distance = 14.0;  // m between start and goal of sampled problems
  Budget budget;                       // {"budget_ms":200} or {"budget_iters":N}
  bool simulate = true;                // fly each trajectory in the simulator
  // "simulation": {...}: the simulator's effects (sim/sim_settings.hpp; defaults: the paper's).
  SimOptions simulation;
  int threads = 0;  // 0: one per core

  // The limits the spec was admitted under (not part of its JSON): prepare_map admits stored
  // maps, whose size is known only once loaded, against the same limits.
  AdmissionLimits limits;

  int64_t map_count() const;
  int64_t trial_count() const;  // maps x problems x front-ends x back-ends (saturating)
  MapGrids map_grids() const { return {resolution, robot.radius, inflation}; }
  nlohmann::json to_json() const;  // canonical: every key, defaults filled in
};

// Unknown keys, wrong types and out-of-range values are errors naming the key
// ("maps[1].params: unknown parameter 'pp'"). Planner and generator names and parameters are
// checked against their registries. Counts, budgets and every grid a generated map implies are
// admitted against `limits` (error code "limit_exceeded", naming the limit and the value).
Result<ExperimentSpec> parse_experiment_spec(const nlohmann::json& j,
                                             const AdmissionLimits& limits = {});
Result<ExperimentSpec> parse_experiment_spec_text(const std::string& text,
                                                  const AdmissionLimits& limits = {});

}  // namespace mpb

#include "mpbench/experiment/trial.hpp"

#include <cstdio>
#include <exception>

#include "mpbench/backend/flatness.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/dynamics/quadrotor.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/sim/clearance_map.hpp"
#include "mpbench/sim/metrics.hpp"
#include "mpbench/sim/simulator.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

json vec_json(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// Everything a trial line says about where it ran, before any stage.
json line_header(const ExperimentSpec& spec, const MapInstance& map, const TaskKey& key,
                 size_t task_index, size_t backend_index) {
  json line{{"experiment", spec.name},
            {"task_index", task_index},
            {"backend_index", backend_index},
            {"map_index", map.index},
            {"map_uid", map.id},
            {"map_kind", map.record.kind},
            {"map_params", map.record.params},
            {"map_seed", map.record.seed},
            {"ecs",
             {{"density", map.ecs.density},
              {"clutter", map.ecs.clutter},
              {"structure", map.ecs.structure}}},
            {"problem_index", key.problem_index},
            {"frontend", spec.frontends.at(key.frontend_index)},
            {"backend", spec.backends.at(backend_index)},
            {"seed", trial_seed(spec, key)}};
  const bool has_problem = key.problem_index < static_cast<int>(map.problems.size());
  line["start"] = has_problem ? vec_json(map.problems[key.problem_index].start) : json(nullptr);
  line["goal"] = has_problem ? vec_json(map.problems[key.problem_index].goal) : json(nullptr);
  for (const char* k :
       {"frontend_success",    "frontend_reason",     "frontend_ms", "frontend_length_m",
        "frontend_expansions", "frontend_duration_s", "corridor_ms", "polytopes",
        "backend_success",     "backend_reason",      "backend_ms",  "backend_iterations",
        "backend_cost",        "backend_violation",   "duration_s",  "jerk_integral",
        "tracking_error_m",    "rpm3_mean",           "max_speed",   "max_thrust",
        "min_clearance_m",     "sim_diverged"})
    line[k] = nullptr;
  line["success"] = false;
  line["collision"] = false;
  line["failure_stage"] = "";
  line["failure_reason"] = "";
  return line;
}

void fail(json& line, const char* stage, const std::string& reason) {
  line["success"] = false;
  line["failure_stage"] = stage;
  line["failure_reason"] = reason;
}

FrontEndResult run_frontend(const ExperimentSpec& spec, const MapInstance& map,
                            const Problem& problem, const TaskKey& key) {
  const std::string& name = spec.frontends.at(key.frontend_index);
  FrontEndResult result;
  Stopwatch clock;
  try {
    auto planner = make_frontend(name, spec.frontend_params.value(name, json(nullptr)));
    if (!planner) {
      result.status = FrontEndStatus::invalid_input;
      result.reason = planner.error().message;
      return result;
    }
    FrontEndRequest request;
    request.map = &map.inflated;
    request.problem = problem;
    request.limits = spec.robot;
    request.goal_threshold = spec.goal_threshold;
    request.budget = spec.budget;
    request.seed = trial_seed(spec, key);
    result = (*planner)->plan(request);
  } catch (const std::exception& e) {
    result = FrontEndResult{};
    result.status = FrontEndStatus::crash;
    result.reason = e.what();
  }
  if (result.time_ms <= 0) result.time_ms = clock.elapsed_ms();
  return result;
}

BackEndResult run_backend(const ExperimentSpec& spec, const MapInstance& map,
                          const Corridor& corridor, const FrontEndResult& front,
                          const Problem& problem, const std::string& name, uint64_t seed) {
  BackEndResult result;
  Stopwatch clock;
  try {
    auto optimizer = make_backend(name, spec.backend_params.value(name, json(nullptr)));
    if (!optimizer) {
      result.status = BackEndStatus::invalid_input;
      result.reason = optimizer.error().message;
      return result;
    }
    BackEndRequest request;
    request.map = &map.inflated;
    request.corridor = &corridor;
    request.frontend = &front;
    request.problem = problem;
    request.limits = spec.robot;
    request.seed = seed;
    result = (*optimizer)->optimize(request);
  } catch (const std::exception& e) {
    result = BackEndResult{};
    result.status = BackEndStatus::crash;
    result.reason = e.what();
  }
  if (result.time_ms <= 0) result.time_ms = clock.elapsed_ms();
  return result;
}

// Samples of the optimised trajectory for the viewers: t, p, v and the flatness thrust.
json trajectory_samples(const Trajectory& trajectory, const RobotLimits& robot) {
  json out = json::array();
  if (trajectory.empty()) return out;
  const double dt = std::max(0.05, trajectory.duration() / 400.0);
  const FlatThrust flat(robot.mass, robot.gravity);
  for (const auto& s : trajectory.sample(dt)) {
    const double thrust = flat.thrust(s.a);
    out.push_back({s.t, s.p.x(), s.p.y(), s.p.z(), s.v.x(), s.v.y(), s.v.z(), thrust});
  }
  return out;
}

json flown_samples(const SimResult& sim) {
  json out = json::array();
  if (sim.samples.empty()) return out;
  const size_t stride = std::max<size_t>(1, sim.samples.size() / 400);
  for (size_t i = 0; i < sim.samples.size(); i += stride) {
    const auto& s = sim.samples[i];
    out.push_back({s.t, s.p.x(), s.p.y(), s.p.z()});
  }
  return out;
}

// Metrics of a trajectory the back-end reported as solved; decides total success.
void evaluate(const ExperimentSpec& spec, const MapInstance& map, const Trajectory& trajectory,
              json& line, TrialArtifacts& artifacts) {
  line["duration_s"] = trajectory.duration();
  line["jerk_integral"] = jerk_squared_integral(trajectory);
  const LimitReport limits = check_limits(trajectory, spec.robot);
  line["max_speed"] = limits.max_speed;
  line["max_thrust"] = limits.max_thrust;
  const CollisionReport collision = map.clearance->check(trajectory, spec.robot.radius);
  line["min_clearance_m"] = collision.min_clearance_m;
  line["collision"] = collision.collision;
  if (spec.simulate) {
    SimOptions options;
    options.sample_stride = 10;  // 50 Hz is plenty for the viewer; metrics use every step
    const SimResult sim = simulate(trajectory, QuadrotorParams::from_limits(spec.robot), options);
    line["tracking_error_m"] = sim.mean_tracking_error_m;
    line["rpm3_mean"] = sim.mean_rotor_speed_cubed;
    line["sim_diverged"] = sim.diverged;
    artifacts.flown = flown_samples(sim);
  }
  if (collision.collision) {
    char where[64];
    std::snprintf(where, sizeof where, "collision: first contact at t = %.2f s", collision.t_first);
    fail(line, "collision", where);
  } else if (!limits.within(spec.robot)) {
    char what[128];
    std::snprintf(what, sizeof what, "limits: max speed %.2f m/s, thrust [%.1f, %.1f] N",
                  limits.max_speed, limits.min_thrust, limits.max_thrust);
    fail(line, "limits", what);
  } else {
    line["success"] = true;
  }
}

}  // namespace

std::vector<TaskKey> expand_tasks(const ExperimentSpec& spec) {
  std::vector<TaskKey> tasks;
  const int maps = spec.map_count();
  tasks.reserve(static_cast<size_t>(maps) * spec.problems_per_map * spec.frontends.size());
  for (int m = 0; m < maps; ++m)
    for (int p = 0; p < spec.problems_per_map; ++p)
      for (int f = 0; f < static_cast<int>(spec.frontends.size()); ++f) tasks.push_back({m, p, f});
  return tasks;
}

uint64_t trial_seed(const ExperimentSpec& spec, const TaskKey& key) {
  // Depends on the front-end's name, not its position, so adding a planner to a spec does not
  // change the others' seeds.
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the name
  for (char c : spec.frontends.at(key.frontend_index))
    h = (h ^ static_cast<uint8_t>(c)) * 1099511628211ull;
  const uint64_t map_seed = derive_seed(spec.seed, static_cast<uint64_t>(key.map_index));
  return derive_seed(derive_seed(map_seed, 1000 + static_cast<uint64_t>(key.problem_index)), h) >>
         11;  // 53 bits: exact in JSON numbers
}

const std::vector<std::string>& timing_fields() {
  static const std::vector<std::string> kFields = {"frontend_ms", "corridor_ms", "backend_ms"};
  return kFields;
}

std::vector<TrialResult> run_task(const ExperimentSpec& spec, const MapInstance& map,
                                  const TaskKey& key) {
  const auto tasks_per_map = static_cast<size_t>(spec.problems_per_map) * spec.frontends.size();
  const size_t task_index = static_cast<size_t>(key.map_index) * tasks_per_map +
                            static_cast<size_t>(key.problem_index) * spec.frontends.size() +
                            static_cast<size_t>(key.frontend_index);
  std::vector<TrialResult> results(spec.backends.size());
  for (size_t b = 0; b < results.size(); ++b)
    results[b].line = line_header(spec, map, key, task_index, b);

  if (!map.error.empty()) {
    for (auto& r : results) fail(r.line, "map", map.error);
    return results;
  }
  if (key.problem_index >= static_cast<int>(map.problems.size())) {
    for (auto& r : results)
      fail(r.line, "problem", "no feasible start/goal pair was found on this map");
    return results;
  }
  const Problem& problem = map.problems[key.problem_index];

  const FrontEndResult front = run_frontend(spec, map, problem, key);
  for (auto& r : results) {
    r.line["frontend_success"] = front.success();
    r.line["frontend_reason"] = front.success()
                                    ? ""
                                    : std::string(to_string(front.status)) +
                                          (front.reason.empty() ? "" : ": " + front.reason);
    r.line["frontend_ms"] = front.time_ms;
    r.line["frontend_length_m"] = front.length_m;
    r.line["frontend_expansions"] = front.expansions;
    r.line["frontend_duration_s"] = front.duration_s;
    r.artifacts.frontend_path = front.path;
  }
  if (!front.success()) {
    for (auto& r : results) fail(r.line, "frontend", r.line["frontend_reason"]);
    return results;
  }

  Stopwatch corridor_clock;
  Result<Corridor> corridor = [&]() -> Result<Corridor> {
    try {
      return build_corridor(map.inflated, front.path);
    } catch (const std::exception& e) {
      return Error{"crash", e.what()};
    }
  }();
  const double corridor_ms = corridor_clock.elapsed_ms();
  for (auto& r : results) r.line["corridor_ms"] = corridor_ms;
  if (!corridor) {
    for (auto& r : results) fail(r.line, "corridor", corridor.error().message);
    return results;
  }
  for (auto& r : results) {
    r.line["polytopes"] = corridor->polytopes.size();
    for (const auto& poly : corridor->polytopes) r.artifacts.polytopes.emplace_back(poly.A, poly.b);
  }

  for (size_t b = 0; b < results.size(); ++b) {
    json& line = results[b].line;
    const BackEndResult back =
        run_backend(spec, map, *corridor, front, problem, spec.backends[b], trial_seed(spec, key));
    line["backend_success"] = back.success();
    line["backend_reason"] = back.success() ? ""
                                            : std::string(to_string(back.status)) +
                                                  (back.reason.empty() ? "" : ": " + back.reason);
    line["backend_ms"] = back.time_ms;
    line["backend_iterations"] = back.iterations;
    line["backend_cost"] = std::isfinite(back.cost) ? json(back.cost) : json(nullptr);
    line["backend_violation"] =
        std::isfinite(back.max_violation) ? json(back.max_violation) : json(nullptr);
    if (!back.trajectory.empty())
      results[b].artifacts.trajectory = trajectory_samples(back.trajectory, spec.robot);
    if (!back.success()) {
      fail(line, "backend", line["backend_reason"]);
      continue;
    }
    try {
      evaluate(spec, map, back.trajectory, line, results[b].artifacts);
    } catch (const std::exception& e) {
      fail(line, "backend", std::string("evaluation failed: ") + e.what());
    }
  }
  return results;
}

nlohmann::json artifacts_to_json(const TrialArtifacts& artifacts) {
  json path = json::array();
  for (const auto& p : artifacts.frontend_path) path.push_back(vec_json(p));
  json polys = json::array();
  for (const auto& [A, b] : artifacts.polytopes) {
    json rows = json::array();
    for (int i = 0; i < A.rows(); ++i) rows.push_back({A(i, 0), A(i, 1), A(i, 2)});
    polys.push_back({{"A", rows}, {"b", std::vector<double>(b.data(), b.data() + b.size())}});
  }
  return {{"frontend_path", path},
          {"polytopes", polys},
          {"trajectory", artifacts.trajectory},
          {"flown", artifacts.flown}};
}

}  // namespace mpb

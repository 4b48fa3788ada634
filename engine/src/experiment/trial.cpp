#include "mpbench/experiment/trial.hpp"

#include <array>
#include <cmath>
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
#include "mpbench/sim/sim_settings.hpp"
#include "mpbench/sim/simulator.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

json vec_json(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

std::array<double, 3> point(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Parameters as the planner sees them: every declared one, defaults filled in.
json resolved_params(const Result<ParamSpecs>& specs, const json& given, const std::string& name) {
  if (!specs) return nullptr;
  auto values = resolve_params(*specs, given, name);
  return values ? values->to_json() : json(nullptr);
}

// The simulator's settings (every spec key, sim/sim_settings.hpp) and the vehicle it flies.
json sim_settings(const SimOptions& o, const QuadrotorParams& robot_vehicle) {
  const QuadrotorParams q = airframe_params(o.airframe, robot_vehicle);
  const Se3Gains g = o.resolved_gains(q);
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json j = sim_options_to_json(o);
  j["gains"] = {{"k_position", vec(g.k_position)},
                {"k_velocity", vec(g.k_velocity)},
                {"k_attitude", vec(g.k_attitude)},
                {"k_rate", vec(g.k_rate)}};
  j["vehicle"] = {{"mass", q.mass},
                  {"gravity", q.gravity},
                  {"inertia", vec(q.inertia)},
                  {"arm_length", q.arm_length},
                  {"torque_coefficient", q.torque_coefficient},
                  {"max_thrust", q.max_thrust},
                  {"thrust_coefficient", o.thrust_coefficient(q)}};
  return j;
}

// The spec's simulation settings as a trial flies them: 100 Hz samples for the viewer and the
// flown-path check (metrics use every step), and the trial seed for the initial heading, the
// noise and the gusts (both back-ends meet the same ones, so pairs compare on equal terms).
SimOptions trial_sim_options(const ExperimentSpec& spec, uint64_t seed) {
  SimOptions options = spec.simulation;
  options.sample_stride = std::max(1, static_cast<int>(std::lround(options.physics_rate_hz / 100)));
  options.seed = seed;
  return options;
}

// Everything a record says about where and with what it ran, before any stage.
TrialRecord record_header(const ExperimentSpec& spec, const MapInstance& map, const TaskKey& key,
                          size_t task_index, size_t backend_index, uint64_t seed) {
  TrialRecord r;
  r.experiment = spec.name;
  r.task_index = static_cast<int64_t>(task_index);
  r.backend_index = static_cast<int64_t>(backend_index);
  r.map_index = map.index;
  r.map_uid = map.id;
  r.map_kind = map.record.kind;
  r.map_params = map.record.params;
  r.map_seed = static_cast<int64_t>(map.record.seed);
  if (map.error.empty()) {
    r.ecs = EcsValue{map.ecs.density, map.ecs.clutter, map.ecs.structure};
    r.map_origin = point(map.planning.origin());
    r.map_size = point(map.planning.size());
  }
  r.resolution = spec.resolution;
  r.inflation = spec.inflation;
  r.goal_threshold = spec.goal_threshold;
  r.problem_index = key.problem_index;
  if (key.problem_index < static_cast<int>(map.problems.size())) {
    r.start = point(map.problems[key.problem_index].start);
    r.goal = point(map.problems[key.problem_index].goal);
  }
  r.frontend = spec.frontends.at(key.frontend_index);
  r.backend = spec.backends.at(backend_index);
  r.seed = static_cast<int64_t>(seed);
  r.frontend_params =
      resolved_params(frontend_params(r.frontend),
                      spec.frontend_params.value(r.frontend, json(nullptr)), r.frontend);
  r.backend_params = resolved_params(
      backend_params(r.backend), spec.backend_params.value(r.backend, json(nullptr)), r.backend);
  if (spec.simulate)
    r.sim_params =
        sim_settings(trial_sim_options(spec, seed), QuadrotorParams::from_limits(spec.robot));
  r.robot = to_json(spec.robot);
  if (spec.budget.iterations)
    r.budget_iters = *spec.budget.iterations;
  else
    r.budget_ms = spec.budget.time_ms;
  return r;
}

void fail(TrialRecord& r, const char* stage, const std::string& reason) {
  r.success = false;
  r.failure_stage = stage;
  r.failure_reason = reason;
}

FrontEndResult run_frontend(const ExperimentSpec& spec, const MapInstance& map,
                            const Problem& problem, const TaskKey& key, uint64_t seed) {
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
    request.seed = seed;
    // Map-level set-up and working memory first touched on this thread are not planning time.
    (*planner)->prepare(request);
    clock.restart();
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

// Metrics of a trajectory the back-end reported as solved; decides total success. The
// simulated flight must neither diverge nor touch an obstacle: the paper checks the odometry.
void evaluate(const ExperimentSpec& spec, const MapInstance& map, const Trajectory& trajectory,
              uint64_t seed, TrialRecord& r, TrialArtifacts& artifacts) {
  r.duration_s = trajectory.duration();
  r.jerk_integral = jerk_squared_integral(trajectory);
  const LimitReport limits = check_limits(trajectory, spec.robot);
  r.max_speed = limits.max_speed;
  r.max_thrust = limits.max_thrust;
  const CollisionReport collision = map.clearance->check(trajectory, spec.robot.radius);
  r.min_clearance_m = collision.min_clearance_m;
  r.collision = collision.collision;
  std::optional<SimResult> sim;
  CollisionReport flown;
  if (spec.simulate) {
    sim = simulate(trajectory, QuadrotorParams::from_limits(spec.robot),
                   trial_sim_options(spec, seed));
    r.tracking_error_m = sim->mean_tracking_error_m;
    r.max_tracking_error_m = sim->max_tracking_error_m;
    r.rotor_cubed_integral = sim->rotor_speed_cubed_integral;
    r.rpm3_mean = sim->mean_rotor_speed_cubed;
    r.saturated_fraction = sim->saturated_fraction;
    r.sim_diverged = sim->diverged;
    if (!sim->diverged) flown = check_flown(*map.clearance, *sim, spec.robot.radius);
    artifacts.flown = flown_samples(*sim);
  }
  if (collision.collision) {
    char where[64];
    std::snprintf(where, sizeof where, "collision: first contact at t = %.2f s", collision.t_first);
    fail(r, "collision", where);
  } else if (!limits.within(spec.robot)) {
    char what[128];
    std::snprintf(what, sizeof what, "limits: max speed %.2f m/s, thrust [%.1f, %.1f] N",
                  limits.max_speed, limits.min_thrust, limits.max_thrust);
    fail(r, "limits", what);
  } else if (sim && sim->diverged) {
    fail(r, "flight", "diverged: " + sim->reason);
  } else if (flown.collision) {
    char where[64];
    std::snprintf(where, sizeof where, "collision: flown path at t = %.2f s", flown.t_first);
    fail(r, "flight", where);
  } else {
    r.success = true;
  }
}

std::string reason_of(std::string_view status, const std::string& detail) {
  return std::string(status) + (detail.empty() ? "" : ": " + detail);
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

std::vector<TrialResult> run_trial(const ExperimentSpec& spec, const MapInstance& map,
                                   const TaskKey& key, std::optional<uint64_t> seed) {
  const uint64_t trial = seed ? *seed : trial_seed(spec, key);
  const auto tasks_per_map = static_cast<size_t>(spec.problems_per_map) * spec.frontends.size();
  const size_t task_index = static_cast<size_t>(key.map_index) * tasks_per_map +
                            static_cast<size_t>(key.problem_index) * spec.frontends.size() +
                            static_cast<size_t>(key.frontend_index);
  std::vector<TrialResult> results(spec.backends.size());
  for (size_t b = 0; b < results.size(); ++b)
    results[b].record = record_header(spec, map, key, task_index, b, trial);

  if (!map.error.empty()) {
    for (auto& r : results) fail(r.record, "map", map.error);
    return results;
  }
  if (key.problem_index >= static_cast<int>(map.problems.size())) {
    for (auto& r : results)
      fail(r.record, "problem", "no feasible start/goal pair was found on this map");
    return results;
  }
  const Problem& problem = map.problems[key.problem_index];

  const FrontEndResult front = run_frontend(spec, map, problem, key, trial);
  const std::string front_reason =
      front.success() ? "" : reason_of(to_string(front.status), front.reason);
  for (auto& r : results) {
    r.record.frontend_success = front.success();
    r.record.frontend_reason = front_reason;
    r.record.frontend_ms = front.time_ms;
    r.record.frontend_roundtrip_ms = front.roundtrip_ms;
    r.record.frontend_length_m = front.length_m;
    r.record.frontend_expansions = front.expansions;
    r.record.frontend_duration_s = front.duration_s;
    r.artifacts.frontend_path = front.path;
  }
  if (!front.success()) {
    for (auto& r : results) fail(r.record, "frontend", front_reason);
    return results;
  }

  Stopwatch corridor_clock;
  Result<Corridor> corridor = [&]() -> Result<Corridor> {
    try {
      return build_corridor(map.inflated, front.path, {},
                            {&map.planning, spec.robot.radius, body_faces(spec)});
    } catch (const std::exception& e) {
      return Error{"crash", e.what()};
    }
  }();
  const double corridor_ms = corridor_clock.elapsed_ms();
  for (auto& r : results) r.record.corridor_ms = corridor_ms;
  if (!corridor) {
    for (auto& r : results) fail(r.record, "corridor", corridor.error().message);
    return results;
  }
  for (auto& r : results) {
    r.record.polytopes = static_cast<int64_t>(corridor->polytopes.size());
    for (const auto& poly : corridor->polytopes) r.artifacts.polytopes.emplace_back(poly.A, poly.b);
  }

  for (size_t b = 0; b < results.size(); ++b) {
    TrialRecord& r = results[b].record;
    const BackEndResult back =
        run_backend(spec, map, *corridor, front, problem, spec.backends[b], trial);
    const std::string back_reason =
        back.success() ? "" : reason_of(to_string(back.status), back.reason);
    r.backend_success = back.success();
    r.backend_reason = back_reason;
    r.backend_ms = back.time_ms;
    r.backend_roundtrip_ms = back.roundtrip_ms;
    r.backend_iterations = back.iterations;
    if (std::isfinite(back.cost)) r.backend_cost = back.cost;
    if (std::isfinite(back.max_violation)) r.backend_violation = back.max_violation;
    if (!back.trajectory.empty())
      results[b].artifacts.trajectory = trajectory_samples(back.trajectory, spec.robot);
    if (!back.success()) {
      fail(r, "backend", back_reason);
      continue;
    }
    try {
      evaluate(spec, map, back.trajectory, trial, r, results[b].artifacts);
    } catch (const std::exception& e) {
      fail(r, "backend", std::string("evaluation failed: ") + e.what());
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

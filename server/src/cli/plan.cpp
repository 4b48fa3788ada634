// `mpbench plan`: the whole two-stage pipeline on one stored map: front-end on the inflated
// map, safe flight corridor, back-end (docs/backends.md). Bad input exits non-zero with a
// message on stderr; a planning failure at any stage is a result, printed with exit 0.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/planning_args.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb::cli {
namespace {

constexpr const char* kUsage =
    "usage: mpbench plan --map FILE.mpmap --frontend NAME --backend NAME --start x,y,z\n"
    "         --goal x,y,z [--seed S] [--budget-ms B] [--budget-iters N] [--inflate R (0.3)]\n"
    "         [--frontend-param key=value ...] [--backend-param key=value ...]\n"
    "         [--sample-dt DT (0.1 s)] [--json]";

nlohmann::json vec(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}

struct Outcome {
  nlohmann::json j;
  bool bad_input = false;  // start/goal unusable, not a planning outcome
  std::string message;
};

void fail(Outcome& out, const std::string& stage, const std::string& reason) {
  out.j["success"] = false;
  out.j["failure_stage"] = stage;
  out.j["failure_reason"] = reason;
}

Outcome run_plan(const VoxelMap& inflated, FrontEnd& frontend, BackEnd& backend,
                 const FrontEndRequest& req, double sample_dt) {
  Outcome out;
  out.j = {{"success", false},    {"frontend_ms", 0.0},  {"corridor_ms", 0.0},
           {"backend_ms", 0.0},   {"duration_s", 0.0},   {"max_speed", 0.0},
           {"max_thrust", 0.0},   {"polytopes", 0},      {"trajectory", nlohmann::json::array()},
           {"failure_stage", ""}, {"failure_reason", ""}};
  const FrontEndResult front = frontend.plan(req);
  out.j["frontend_ms"] = front.time_ms;
  out.j["frontend_status"] = std::string(to_string(front.status));
  out.j["frontend_length_m"] = front.length_m;
  if (!front.success()) {
    fail(out, "frontend", std::string(to_string(front.status)) + ": " + front.reason);
    out.bad_input = front.status == FrontEndStatus::start_in_collision ||
                    front.status == FrontEndStatus::goal_in_collision ||
                    front.status == FrontEndStatus::invalid_input;
    out.message = front.reason;
    return out;
  }

  Stopwatch corridor_clock;
  const Result<Corridor> corridor = build_corridor(inflated, front.path);
  out.j["corridor_ms"] = corridor_clock.elapsed_ms();
  if (!corridor) {
    fail(out, "corridor", corridor.error().message);
    return out;
  }
  out.j["polytopes"] = corridor->polytopes.size();

  BackEndRequest breq;
  breq.map = &inflated;
  breq.corridor = &*corridor;
  breq.frontend = &front;
  breq.problem = req.problem;
  breq.limits = req.limits;
  breq.seed = req.seed;
  const BackEndResult back = backend.optimize(breq);
  out.j["backend_ms"] = back.time_ms;
  out.j["backend_status"] = std::string(to_string(back.status));
  out.j["backend_reason"] = back.reason;
  out.j["iterations"] = back.iterations;
  out.j["cost"] = back.cost;
  out.j["max_violation"] = back.max_violation;
  if (!back.trajectory.empty()) {
    const Trajectory& t = back.trajectory;
    double max_speed = 0, max_thrust = 0;
    nlohmann::json samples = nlohmann::json::array();
    for (const TrajectorySample& s : t.sample(sample_dt)) {
      max_speed = std::max(max_speed, s.v.norm());
      max_thrust = std::max(
          max_thrust, req.limits.mass * (s.a + Eigen::Vector3d(0, 0, req.limits.gravity)).norm());
      samples.push_back({{"t", s.t}, {"p", vec(s.p)}, {"v", vec(s.v)}});
    }
    out.j["duration_s"] = t.duration();
    out.j["max_speed"] = max_speed;
    out.j["max_thrust"] = max_thrust;
    out.j["trajectory"] = samples;
  }
  if (!back.success()) {
    fail(out, "backend", std::string(to_string(back.status)) + ": " + back.reason);
    return out;
  }
  out.j["success"] = true;
  return out;
}

void print_text(const nlohmann::json& j) {
  std::printf("%s + %s: %s\n", j["frontend"].get<std::string>().c_str(),
              j["backend"].get<std::string>().c_str(),
              j["success"].get<bool>() ? "success" : "failed");
  if (!j["success"].get<bool>())
    std::printf("  failed at %s: %s\n", j["failure_stage"].get<std::string>().c_str(),
                j["failure_reason"].get<std::string>().c_str());
  std::printf("  front-end %.2f ms, corridor %.2f ms (%d polytopes), back-end %.2f ms\n",
              j["frontend_ms"].get<double>(), j["corridor_ms"].get<double>(),
              j["polytopes"].get<int>(), j["backend_ms"].get<double>());
  std::printf("  duration %.3f s, max speed %.3f m/s, max thrust %.3f N, %zu samples\n",
              j["duration_s"].get<double>(), j["max_speed"].get<double>(),
              j["max_thrust"].get<double>(), j["trajectory"].size());
}

}  // namespace

MPB_COMMAND(plan, "run front-end, corridor and back-end on a stored map") {
  const std::string map_path = args.required("map");
  const std::string frontend_name = args.required("frontend");
  const std::string backend_name = args.required("backend");
  FrontEndRequest req = read_planning_request(args);
  const double inflate = args.number("inflate", 0.3);
  if (!(inflate >= 0)) throw UsageError("--inflate must be non-negative");
  const double sample_dt = args.number("sample-dt", 0.1);
  if (!(sample_dt > 0)) throw UsageError("--sample-dt must be positive");
  const nlohmann::json frontend_params = args.key_values("frontend-param");
  const nlohmann::json backend_params = args.key_values("backend-param");
  const bool json = args.flag("json");
  args.finish();

  auto frontend = make_frontend(frontend_name, frontend_params);
  if (!frontend) {
    std::cerr << "mpbench plan: error: " << frontend.error().message << "\n";
    return 2;
  }
  auto backend = make_backend(backend_name, backend_params);
  if (!backend) {
    std::cerr << "mpbench plan: error: " << backend.error().message << "\n";
    return 2;
  }
  auto map = load_mpmap(map_path);
  if (!map) {
    std::cerr << "mpbench plan: error: " << map.error().message << "\n";
    return 1;
  }
  const VoxelMap inflated = map->inflated(inflate);
  req.map = &inflated;
  Outcome out = run_plan(inflated, **frontend, **backend, req, sample_dt);
  out.j["frontend"] = frontend_name;
  out.j["backend"] = backend_name;
  if (json)
    std::cout << out.j.dump() << "\n";
  else
    print_text(out.j);
  if (out.bad_input) std::cerr << "mpbench plan: error: " << out.message << "\n";
  return out.bad_input ? 1 : 0;
}

}  // namespace mpb::cli

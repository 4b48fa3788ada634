// `mpbench plan`: one trial on one stored map, through the same run_trial as `mpbench run` and
// the server (front-end on the inflated map, safe flight corridor, back-end, collision and limit
// checks, simulator), so it reports the same record with the same success test. Bad input
// exits non-zero with a message on stderr; a planning failure at any stage is a result, printed
// with exit 0.
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/planners_option.hpp"
#include "cli/planning_args.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/trial.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb::cli {
namespace {

constexpr const char* kPlanUsage =
    "usage: mpbench plan --map FILE.mpmap --frontend NAME --backend NAME --start x,y,z\n"
    "         --goal x,y,z [--seed S] [--budget-ms B] [--budget-iters N] [--inflate R (0.3)]\n"
    "         [--frontend-param key=value ...] [--backend-param key=value ...]\n"
    "         [--no-simulate] [--json]";

// Statuses that mean the request itself was unusable, not that planning failed.
bool bad_input(const TrialRecord& r) {
  if (r.failure_stage != "frontend" || !r.frontend_reason) return false;
  for (FrontEndStatus s : {FrontEndStatus::start_in_collision, FrontEndStatus::goal_in_collision,
                           FrontEndStatus::invalid_input})
    if (r.frontend_reason->rfind(to_string(s), 0) == 0) return true;
  return false;
}

std::string number(const OptReal& v, const char* format) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

void print_text(const TrialRecord& r, size_t samples) {
  std::printf("%s + %s: %s\n", r.frontend.c_str(), r.backend.c_str(),
              r.success ? "success" : "failed");
  if (!r.success)
    std::printf("  failed at %s: %s\n", r.failure_stage.c_str(), r.failure_reason.c_str());
  std::printf("  front-end %s ms, corridor %s ms (%lld polytopes), back-end %s ms\n",
              number(r.frontend_ms, "%.2f").c_str(), number(r.corridor_ms, "%.2f").c_str(),
              static_cast<long long>(r.polytopes.value_or(0)),
              number(r.backend_ms, "%.2f").c_str());
  std::printf("  duration %s s, max speed %s m/s, max thrust %s N, clearance %s m, %zu samples\n",
              number(r.duration_s, "%.3f").c_str(), number(r.max_speed, "%.3f").c_str(),
              number(r.max_thrust, "%.3f").c_str(), number(r.min_clearance_m, "%.3f").c_str(),
              samples);
  if (r.tracking_error_m)
    std::printf("  simulator: tracking error %s m, RPM^3 %s\n",
                number(r.tracking_error_m, "%.4f").c_str(), number(r.rpm3_mean, "%.3e").c_str());
}

}  // namespace

MPB_COMMAND(plan, "one trial (front-end, corridor, back-end, checks, simulator) on a stored map") {
  load_planners_option(args);
  const std::string map_path = args.required("map");
  ExperimentSpec spec;
  spec.name = "plan";
  spec.frontends = {args.required("frontend")};
  spec.backends = {args.required("backend")};
  const FrontEndRequest req = read_planning_request(args);
  spec.budget = req.budget;
  spec.inflation = args.number("inflate", spec.inflation);
  if (!(spec.inflation >= 0 && spec.inflation <= 2))
    throw UsageError("--inflate must be in [0, 2]");
  spec.frontend_params = {{spec.frontends[0], args.key_values("frontend-param")}};
  spec.backend_params = {{spec.backends[0], args.key_values("backend-param")}};
  spec.simulate = !args.flag("no-simulate");
  const bool json = args.flag("json");
  args.finish();

  auto loaded = load_mpmap(map_path);
  if (!loaded) {
    std::cerr << "mpbench plan: error: " << loaded.error().message << "\n";
    return 1;
  }
  // The map as the runner prepares a stored map file, at the file's own resolution and with
  // the given problem instead of sampled ones.
  MapSetSpec set;
  set.kind = "file";
  set.count = 1;
  set.files = {map_path};
  spec.maps = {set};
  spec.resolution = loaded->resolution();
  spec.problems_per_map = 1;
  // Planner names and parameters checked as for an experiment.
  auto parsed = parse_experiment_spec(spec.to_json());
  if (!parsed) {
    std::cerr << "mpbench plan: error: " << parsed.error().message << "\n";
    return 2;
  }
  spec = std::move(*parsed);
  spec.problems_per_map = 0;  // nothing to sample: the problem is given
  auto map = prepare_map(spec, 0);
  if (!map) {
    std::cerr << "mpbench plan: error: " << map.error().message << "\n";
    return 1;
  }
  map->problems = {req.problem};
  spec.problems_per_map = 1;

  const TrialResult result = run_trial(spec, *map, TaskKey{0, 0, 0}, req.seed).at(0);
  if (json) {
    nlohmann::json out = to_json(result.record);
    out["artifacts"] = artifacts_to_json(result.artifacts);
    std::cout << out.dump() << "\n";
  } else {
    print_text(result.record, result.artifacts.trajectory.size());
  }
  if (bad_input(result.record)) {
    std::cerr << "mpbench plan: error: " << result.record.failure_reason << "\n";
    return 1;
  }
  return 0;
}

}  // namespace mpb::cli

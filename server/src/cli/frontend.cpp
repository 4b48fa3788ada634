// `mpbench frontend`: run one front-end planner on a stored map (docs/frontends.md). Bad input
// exits non-zero with a message on stderr; a planning failure is a result, printed with exit 0.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/planners_option.hpp"
#include "cli/planning_args.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb::cli {
namespace {

constexpr const char* kFrontendUsage =
    "usage: mpbench frontend --map FILE.mpmap --planner NAME --start x,y,z --goal x,y,z\n"
    "         [--seed S] [--budget-ms B] [--budget-iters N] [--inflate R (default 0.3;\n"
    "         the floor is inflated alike, as in trials)]\n"
    "         [--goal-threshold M (default 1)] [--param key=value ...] [--json]\n"
    "       mpbench frontend --params NAME   (the planner's parameters as JSON; a back-end's too)";

nlohmann::json to_json(const std::string& planner, const FrontEndResult& r) {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& p : r.path) path.push_back({p.x(), p.y(), p.z()});
  nlohmann::json j = {{"success", r.success()},
                      {"planner", planner},
                      {"status", std::string(to_string(r.status))},
                      {"failure_reason", r.success() ? "" : std::string(to_string(r.status))},
                      {"reason", r.reason},
                      {"time_ms", r.time_ms},
                      {"path", path},
                      {"length_m", r.length_m},
                      {"expansions", r.expansions},
                      {"duration_s", r.duration_s}};
  if (!r.states.empty()) {
    nlohmann::json states = nlohmann::json::array();
    for (const auto& s : r.states)
      states.push_back({{"t", s.t},
                        {"p", {s.p.x(), s.p.y(), s.p.z()}},
                        {"v", {s.v.x(), s.v.y(), s.v.z()}},
                        {"a", {s.a.x(), s.a.y(), s.a.z()}}});
    j["states"] = states;
  }
  return j;
}

void print_text(const std::string& planner, const FrontEndResult& r) {
  std::printf("%s: %s in %.2f ms, %lld expansions\n", planner.c_str(),
              std::string(to_string(r.status)).c_str(), r.time_ms,
              static_cast<long long>(r.expansions));
  if (!r.success()) {
    std::printf("  reason: %s\n", r.reason.c_str());
    return;
  }
  std::printf("  length %.3f m, %zu waypoints", r.length_m, r.path.size());
  if (r.duration_s > 0) std::printf(", duration %.2f s, %zu states", r.duration_s, r.states.size());
  std::printf("\n");
  for (const auto& p : r.path) std::printf("  %.3f %.3f %.3f\n", p.x(), p.y(), p.z());
}

}  // namespace

MPB_COMMAND(frontend, "plan a path with one front-end on a stored map") {
  load_planners_option(args);
  if (auto name = args.option("params")) {
    args.finish();
    // A back-end's too, so that scripts/tune.py can tune both planners of a pair.
    const auto backends = known_backend_names();
    const bool backend = std::find(backends.begin(), backends.end(), *name) != backends.end();
    auto specs = backend ? backend_params(*name) : frontend_params(*name);
    if (!specs) {
      std::cerr << "mpbench frontend: error: " << specs.error().message << "\n";
      return 1;
    }
    std::cout << describe_params(*specs).dump(2) << "\n";
    return 0;
  }
  const std::string map_path = args.required("map");
  const std::string planner = args.required("planner");
  FrontEndRequest req = read_planning_request(args);
  const double inflate = args.number("inflate", 0.3);
  if (!(inflate >= 0)) throw UsageError("--inflate must be non-negative");
  req.goal_threshold = args.number("goal-threshold", req.goal_threshold);
  if (!(req.goal_threshold >= 0)) throw UsageError("--goal-threshold must be non-negative");
  const nlohmann::json params = args.key_values("param");
  const bool json = args.flag("json");
  args.finish();

  auto made = make_frontend(planner, params);
  if (!made) {
    std::cerr << "mpbench frontend: error: " << made.error().message << "\n";
    return 2;
  }
  auto map = load_mpmap(map_path);
  if (!map) {
    std::cerr << "mpbench frontend: error: " << map.error().message << "\n";
    return 1;
  }
  // The map the trials' front-ends plan on (the floor an obstacle, inflated alike), so a plan
  // made here is the plan a trial on this map makes.
  ExperimentSpec spec;
  spec.inflation = inflate;
  const VoxelMap inflated = trial_inflated_map(spec, *map);
  req.map = &inflated;
  (*made)->prepare(req);  // sizing working memory is not planning time
  const FrontEndResult result = (*made)->plan(req);
  if (json)
    std::cout << to_json(planner, result).dump() << "\n";
  else
    print_text(planner, result);
  // Start or goal out of the map or in an obstacle is bad input, not a planning outcome.
  const bool bad_input = result.status == FrontEndStatus::start_in_collision ||
                         result.status == FrontEndStatus::goal_in_collision ||
                         result.status == FrontEndStatus::invalid_input;
  if (bad_input) std::cerr << "mpbench frontend: error: " << result.reason << "\n";
  return bad_input ? 1 : 0;
}

}  // namespace mpb::cli

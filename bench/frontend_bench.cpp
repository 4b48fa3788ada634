// Front-end benchmarks on default 20 x 10 x 5 m maze and obstacle maps at 0.1 m, inflated by
// 0.3 m (issue 3 targets on the 2-core machine: JPS <= 10 ms median, MPL and Dispersion <= 100 ms
// median on obstacle maps; RRT* and SST use their 0.2 s budget and report success rates).
// One benchmark per (planner, map kind) plans every problem once: MPB_BENCH_MAPS maps per kind
// (default 10) with MPB_BENCH_PROBLEMS problems each (default 10), and reports the median and
// 90th percentile planning time, the success rate and mean expansions as counters. The budget is
// the paper's 0.2 s unless MPB_BENCH_BUDGET_MS says otherwise (e.g. 5000 for unclipped medians).
// MPB_BENCH_PARAMS_<PLANNER> is a JSON object of its parameters, e.g.
// MPB_BENCH_PARAMS_JPS='{"heuristic":"octile"}'.
//   ./build/bench/mpbench_frontend_bench --benchmark_filter='jps|astar'
#include <algorithm>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

using bench::env_int;
using bench::percentile;

struct Case {
  VoxelMap map;  // inflated planning map
  std::vector<Problem> problems;
};

// Built once per kind, on first use, so filtering to one planner does not pay for the others.
const std::vector<Case>& cases(const std::string& kind) {
  static std::map<std::string, std::vector<Case>> cache;
  auto it = cache.find(kind);
  if (it != cache.end()) return it->second;
  std::vector<Case> out;
  const int maps = env_int("MPB_BENCH_MAPS", 10), problems = env_int("MPB_BENCH_PROBLEMS", 10);
  for (int m = 0; m < maps; ++m) {
    const uint64_t seed = 1000 + static_cast<uint64_t>(m);
    auto env = generate_environment(kind, nlohmann::json::object(), seed);
    if (!env) continue;
    Case c{env->rasterize(0.1).inflated(0.3), {}};
    c.problems = sample_problems(c.map, env->record, problems, seed);
    out.push_back(std::move(c));
  }
  return cache.emplace(kind, std::move(out)).first->second;
}

void BM_Plan(benchmark::State& state, std::string planner, std::string kind) {
  const auto& all = cases(kind);
  auto made = make_frontend(planner, bench::planner_params(planner));
  if (!made) {
    state.SkipWithError(made.error().message.c_str());
    return;
  }
  auto& frontend = *made;
  std::vector<double> times;
  int solved = 0, total = 0;
  double expansions = 0;
  const int budget_ms = env_int("MPB_BENCH_BUDGET_MS", 200);
  for (auto _ : state) {
    for (const Case& c : all)
      for (const Problem& p : c.problems) {
        FrontEndRequest req;
        req.map = &c.map;
        req.problem = p;
        req.seed = static_cast<uint64_t>(total) + 1;
        req.budget.time_ms = budget_ms;
        frontend->prepare(req);  // untimed, as the runner does it
        const FrontEndResult r = frontend->plan(req);
        times.push_back(r.time_ms);
        solved += r.success() ? 1 : 0;
        expansions += static_cast<double>(r.expansions);
        ++total;
      }
    state.SetIterationTime(percentile(times, 0.5) / 1000.0);
  }
  state.counters["median_ms"] = percentile(times, 0.5);
  state.counters["p90_ms"] = percentile(times, 0.9);
  state.counters["success"] = total ? static_cast<double>(solved) / total : 0;
  state.counters["problems"] = total;
  state.counters["expansions"] = total ? expansions / total : 0;
}

const bool kRegistered = [] {
  for (const std::string& planner : frontend_names())
    for (const char* kind : {"maze", "obstacle"})
      bench::register_problem_set("BM_Plan/" + planner + "/" + kind, BM_Plan, planner,
                                  std::string(kind));
  return true;
}();

}  // namespace
}  // namespace mpb

BENCHMARK_MAIN();

// JPS on the obstacle maps of the paper-scale sweep (issue 12 item 2: p99 <= 50 ms, every
// feasibility-filtered problem solved within the 0.2 s budget). The maps and problems are those
// of `mpbench reproduce --scale paper` (spec seed 2024: maze maps 0-599, obstacle maps 600-1199,
// one problem each), made with prepare_map as the runner makes them, so a map index here is the
// `map_index` of that run's results.jsonl.
//
// BM_JpsSweep/<kind> plans the first MPB_BENCH_MAPS maps of the kind (default 200) and reports
// thread CPU time and wall time per plan (median, p90, p99, max), success and expansions.
// BM_JpsSlow plans the 12 obstacle problems that were slowest in BM_JpsSweep over all 600
// obstacle maps (the idle-machine evidence run of 085f281 drew other problems), MPB_BENCH_REPEAT
// times each (default 5), and takes each problem's least time (other processes' load only adds to
// it) — the problems to profile:
//   perf record -g ./build/bench/mpbench_jps_bench --benchmark_filter=Slow
// The budget is the paper's 0.2 s unless MPB_BENCH_BUDGET_MS says otherwise (5000: unclipped
// times; `within_200ms` still counts the plans a 0.2 s wall-clock budget would have kept);
// MPB_BENCH_PARAMS_JPS sets the planner's parameters (bench_support.hpp). MPB_BENCH_DUMP=FILE
// appends one line per problem: map index, CPU ms, wall ms, expansions, solved.
// BM_JpsFirstPlan/<prepared|unprepared> plans each of the first MPB_BENCH_MAPS obstacle maps
// (default 20) on a thread of its own, twice, and reports the thread CPU time of the first plan
// on the thread and of the repeat (median and max), with or without FrontEnd::prepare() before
// each plan (the runner prepares, outside the front-end's time; without it, plan() sizes and
// first-touches the per-cell arrays and copies the map itself, as every plan did before).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/frontend/registry.hpp"

namespace mpb {
namespace {

using bench::env_int;
using bench::percentile;

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// The spec `mpbench reproduce --scale paper` runs (server/src/cli/reproduce.cpp), front-end
// only: its maps are made from the spec's seed and the map index alone.
const ExperimentSpec& paper_spec() {
  static const ExperimentSpec spec = [] {
    const nlohmann::json j = {{"name", "reproduce-paper"},
                              {"seed", 2024},
                              {"maps",
                               {{{"kind", "maze"}, {"count", 600}, {"params", {{"p", {0.0, 1.0}}}}},
                                {{"kind", "obstacle"}, {"count", 600}}}},
                              {"problems_per_map", 1},
                              {"frontends", {"jps"}},
                              {"backends", {"gcopter"}},
                              {"budget_ms", 200}};
    auto parsed = parse_experiment_spec(j);
    if (!parsed) throw std::runtime_error(parsed.error().message);
    return *parsed;
  }();
  return spec;
}

struct Case {
  int map_index = 0;
  VoxelMap inflated;
  Problem problem;
};

const Case& prepared(int map_index) {
  static std::map<int, Case> cache;
  auto it = cache.find(map_index);
  if (it != cache.end()) return it->second;
  Case c;
  c.map_index = map_index;
  auto map = prepare_map(paper_spec(), map_index);
  if (map && !map->problems.empty()) {
    c.inflated = std::move(map->inflated);
    c.problem = map->problems.front();
  }
  return cache.emplace(map_index, std::move(c)).first->second;
}

void plan_cases(benchmark::State& state, const std::vector<int>& indices, int repeat) {
  auto made = make_frontend("jps", bench::planner_params("jps"));
  if (!made) {
    state.SkipWithError(made.error().message.c_str());
    return;
  }
  std::vector<const Case*> cases;
  for (int index : indices)
    if (const Case& c = prepared(index); c.inflated.cell_count() > 0) cases.push_back(&c);
  std::vector<double> cpu, wall;
  int solved = 0, total = 0, within = 0;
  const char* dump_path = std::getenv("MPB_BENCH_DUMP");
  std::FILE* dump = dump_path ? std::fopen(dump_path, "a") : nullptr;
  double expansions = 0;
  const int budget_ms = env_int("MPB_BENCH_BUDGET_MS", 200);
  for (auto _ : state) {
    for (const Case* c : cases) {
      // Each problem's least time over its repeats: the load of other processes only adds.
      double best_cpu = INFINITY, best_wall = INFINITY;
      int64_t last_expansions = 0;
      bool last_solved = false;
      for (int r = 0; r < repeat; ++r) {
        FrontEndRequest req;
        req.map = &c->inflated;
        req.problem = c->problem;
        req.budget.time_ms = budget_ms;
        (*made)->prepare(req);  // untimed, as the runner does it
        const double c0 = thread_cpu_ms();
        const FrontEndResult result = (*made)->plan(req);
        best_cpu = std::min(best_cpu, thread_cpu_ms() - c0);
        best_wall = std::min(best_wall, result.time_ms);
        solved += result.success() ? 1 : 0;
        expansions += static_cast<double>(result.expansions);
        last_expansions = result.expansions;
        last_solved = result.success();
        ++total;
      }
      cpu.push_back(best_cpu);
      wall.push_back(best_wall);
      within += last_solved && best_wall <= 200.0 ? 1 : 0;
      if (dump)
        std::fprintf(dump, "%d %.3f %.3f %lld %d\n", c->map_index, best_cpu, best_wall,
                     static_cast<long long>(last_expansions), last_solved ? 1 : 0);
    }
    state.SetIterationTime(percentile(cpu, 0.5) / 1000.0);
  }
  state.counters["cpu_median_ms"] = percentile(cpu, 0.5);
  state.counters["cpu_p90_ms"] = percentile(cpu, 0.9);
  state.counters["cpu_p99_ms"] = percentile(cpu, 0.99);
  state.counters["cpu_max_ms"] = percentile(cpu, 1.0);
  state.counters["wall_median_ms"] = percentile(wall, 0.5);
  state.counters["wall_p99_ms"] = percentile(wall, 0.99);
  state.counters["success"] = total ? static_cast<double>(solved) / total : 0;
  state.counters["within_200ms"] = cases.empty() ? 0 : static_cast<double>(within) / cases.size();
  state.counters["plans"] = total;
  if (dump) std::fclose(dump);
  state.counters["expansions"] = total ? expansions / total : 0;
}

void BM_JpsSweep(benchmark::State& state, int first_map) {
  std::vector<int> indices;
  for (int k = 0; k < env_int("MPB_BENCH_MAPS", 200); ++k) indices.push_back(first_map + k);
  plan_cases(state, indices, 1);
}

void BM_JpsSlow(benchmark::State& state) {
  // The slowest jps obstacle problems (map_index) of the 600-map sweep with problems drawn as
  // since 42a13d2 (start and goal inside the box shrunk by the robot radius).
  static const std::vector<int> kSlow = {966, 1103, 977, 633,  1099, 700,
                                         978, 1154, 794, 1168, 910,  1179};
  plan_cases(state, kSlow, env_int("MPB_BENCH_REPEAT", 5));
}

void BM_JpsFirstPlan(benchmark::State& state, bool prepare) {
  std::vector<const Case*> cases;
  for (int k = 0; k < env_int("MPB_BENCH_MAPS", 20); ++k)
    if (const Case& c = prepared(600 + k); c.inflated.cell_count() > 0) cases.push_back(&c);
  std::vector<double> first, repeat, setup;
  bool same_work = true;
  for (auto _ : state) {
    for (const Case* c : cases) {
      std::thread([&] {  // a new thread: its thread-local search arrays are new
        auto made = make_frontend("jps", bench::planner_params("jps"));
        if (!made) return;
        FrontEndRequest req;
        req.map = &c->inflated;
        req.problem = c->problem;
        req.budget.time_ms = 5000;
        int64_t expansions[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
          const double s0 = thread_cpu_ms();
          if (prepare) (*made)->prepare(req);
          const double c0 = thread_cpu_ms();
          expansions[k] = (*made)->plan(req).expansions;
          (k == 0 ? first : repeat).push_back(thread_cpu_ms() - c0);
          if (k == 0) setup.push_back(c0 - s0);
        }
        same_work = same_work && expansions[0] == expansions[1];
      })
          .join();
    }
    state.SetIterationTime(percentile(first, 0.5) / 1000.0);
  }
  state.counters["first_cpu_median_ms"] = percentile(first, 0.5);
  state.counters["first_cpu_max_ms"] = percentile(first, 1.0);
  state.counters["repeat_cpu_median_ms"] = percentile(repeat, 0.5);
  state.counters["repeat_cpu_max_ms"] = percentile(repeat, 1.0);
  state.counters["prepare_cpu_median_ms"] = percentile(setup, 0.5);
  state.counters["same_expansions"] = same_work ? 1 : 0;
  state.counters["plans"] = static_cast<double>(first.size() + repeat.size());
}

const bool kRegistered = [] {
  bench::register_problem_set("BM_JpsSweep/maze", BM_JpsSweep, 0);
  bench::register_problem_set("BM_JpsSweep/obstacle", BM_JpsSweep, 600);
  bench::register_problem_set("BM_JpsSlow/obstacle", BM_JpsSlow);
  bench::register_problem_set("BM_JpsFirstPlan/unprepared", BM_JpsFirstPlan, false);
  bench::register_problem_set("BM_JpsFirstPlan/prepared", BM_JpsFirstPlan, true);
  return true;
}();

}  // namespace
}  // namespace mpb

BENCHMARK_MAIN();

// Corridor and back-end benchmarks on default 20 x 10 x 5 m maze and obstacle maps at 0.1 m,
// inflated by 0.3 m, with JPS paths (issue 4 targets on the 2-core machine: corridor <= 10 ms
// median, gcopter <= 80 ms median, altro <= 60 ms median). MPB_BENCH_MAPS maps per kind
// (default 5) with MPB_BENCH_PROBLEMS problems each (default 4); every problem is solved once
// and the median and 90th percentile of wall-clock and thread CPU time are reported as
// counters (CPU time is the honest number on a shared, loaded machine), with success rates.
// MPB_BENCH_PARAMS_<BACKEND> holds JSON parameters for one back-end. Corridors keep the robot
// radius from the raw map's cell boxes, as the trial builds them; BM_CorridorCentres builds them
// from the inflated map's cell centres alone (the cost of the box clearance is the difference).
//   ./build/bench/mpbench_backend_bench --benchmark_filter='Corridor|gcopter'
#include <time.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include "mpbench/backend/registry.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

using bench::env_int;
using bench::percentile;

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

constexpr double kRobotRadius = 0.2;  // m, the experiment default

struct Case {
  std::shared_ptr<VoxelMap> map;  // inflated planning map, shared by its problems
  std::shared_ptr<VoxelMap> raw;  // the un-inflated map the corridor keeps the radius from
  Problem problem;
  FrontEndResult front;
  Corridor corridor;
};

// Maps, JPS paths and corridors of one kind, built once on first use. JPS gets a generous
// budget: a front-end timeout on the loaded machine is not the back-end's business.
const std::vector<Case>& cases(const std::string& kind) {
  static std::map<std::string, std::vector<Case>> cache;
  auto it = cache.find(kind);
  if (it != cache.end()) return it->second;
  std::vector<Case> out;
  const int maps = env_int("MPB_BENCH_MAPS", 5), problems = env_int("MPB_BENCH_PROBLEMS", 4);
  auto jps = make_frontend("jps");
  for (int m = 0; jps && m < maps; ++m) {
    const uint64_t seed = 2000 + static_cast<uint64_t>(m);
    auto env = generate_environment(kind, nlohmann::json::object(), seed);
    if (!env) continue;
    auto raw = std::make_shared<VoxelMap>(env->rasterize(0.1));
    auto map = std::make_shared<VoxelMap>(raw->inflated(0.3));
    const BodyClearance fits{raw.get(), kRobotRadius + CorridorOptions{}.clearance_margin};
    for (const Problem& p : sample_problems(*map, env->record, problems, seed, 14.0, fits)) {
      FrontEndRequest req;
      req.map = map.get();
      req.problem = p;
      req.budget.time_ms = 1e4;
      Case c{map, raw, p, (*jps)->plan(req), {}};
      if (!c.front.success()) continue;
      auto corridor = build_corridor(*map, c.front.path, {}, {raw.get(), kRobotRadius});
      if (!corridor) continue;
      c.corridor = std::move(*corridor);
      out.push_back(std::move(c));
    }
  }
  return cache.emplace(kind, std::move(out)).first->second;
}

void report(benchmark::State& state, const std::vector<double>& wall,
            const std::vector<double>& cpu) {
  state.counters["median_ms"] = percentile(wall, 0.5);
  state.counters["p90_ms"] = percentile(wall, 0.9);
  state.counters["median_cpu_ms"] = percentile(cpu, 0.5);
  state.counters["p90_cpu_ms"] = percentile(cpu, 0.9);
  state.counters["problems"] = static_cast<double>(wall.size());
}

void BM_Corridor(benchmark::State& state, std::string kind, bool body) {
  const auto& all = cases(kind);
  std::vector<double> wall, cpu, polytopes;
  for (auto _ : state) {
    for (const Case& c : all) {
      const double c0 = cpu_ms();
      Stopwatch clock;
      auto corridor =
          build_corridor(*c.map, c.front.path, {},
                         body ? BodyClearance{c.raw.get(), kRobotRadius} : BodyClearance{});
      wall.push_back(clock.elapsed_ms());
      cpu.push_back(cpu_ms() - c0);
      polytopes.push_back(corridor ? static_cast<double>(corridor->polytopes.size()) : 0);
    }
    state.SetIterationTime(percentile(wall, 0.5) / 1000.0);
  }
  report(state, wall, cpu);
  state.counters["polytopes"] = percentile(polytopes, 0.5);
}

void BM_Backend(benchmark::State& state, std::string name, std::string kind) {
  const auto& all = cases(kind);
  // MPB_BENCH_PARAMS_<NAME> (e.g. MPB_BENCH_PARAMS_GCOPTER='{"rho":32}') overrides defaults.
  auto made = make_backend(name, bench::planner_params(name));
  if (!made) {
    state.SkipWithError(made.error().message.c_str());
    return;
  }
  std::vector<double> wall, cpu;
  int solved = 0;
  double iterations = 0;
  for (auto _ : state) {
    for (const Case& c : all) {
      BackEndRequest req;
      req.map = c.map.get();
      req.corridor = &c.corridor;
      req.frontend = &c.front;
      req.problem = c.problem;
      const double c0 = cpu_ms();
      const BackEndResult r = (*made)->optimize(req);
      cpu.push_back(cpu_ms() - c0);
      wall.push_back(r.time_ms);
      solved += r.success() ? 1 : 0;
      iterations += r.iterations;
    }
    state.SetIterationTime(percentile(wall, 0.5) / 1000.0);
  }
  report(state, wall, cpu);
  state.counters["success"] = wall.empty() ? 0 : solved / static_cast<double>(wall.size());
  state.counters["iterations"] = wall.empty() ? 0 : iterations / static_cast<double>(wall.size());
}

const bool kRegistered = [] {
  for (const char* kind : {"maze", "obstacle"}) {
    bench::register_problem_set(std::string("BM_Corridor/") + kind, BM_Corridor, std::string(kind),
                                true);
    bench::register_problem_set(std::string("BM_CorridorCentres/") + kind, BM_Corridor,
                                std::string(kind), false);
    for (const std::string& name : backend_names())
      bench::register_problem_set("BM_Backend/" + name + "/" + kind, BM_Backend, name,
                                  std::string(kind));
  }
  return true;
}();

}  // namespace
}  // namespace mpb

BENCHMARK_MAIN();

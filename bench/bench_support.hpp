#pragma once
// What the benchmark programs share: environment knobs, percentiles, per-planner parameters and
// the registration of one-shot benchmarks that time a whole problem set.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

namespace mpb::bench {

// A positive integer from the environment, or `fallback` when unset.
inline int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::max(1, std::atoi(v)) : fallback;
}

inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// MPB_BENCH_PARAMS_<NAME> (e.g. MPB_BENCH_PARAMS_JPS='{"heuristic":"octile"}') as a JSON object
// of the planner's parameters; null (the defaults) when unset.
inline nlohmann::json planner_params(const std::string& name) {
  std::string var = "MPB_BENCH_PARAMS_";
  for (char ch : name) var += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const char* given = std::getenv(var.c_str());
  return given ? nlohmann::json::parse(given) : nlohmann::json();
}

// One iteration that runs a whole problem set and reports its median as the manual time (ms).
template <typename Fn, typename... Args>
void register_problem_set(const std::string& name, Fn fn, Args&&... args) {
  benchmark::RegisterBenchmark(name.c_str(), fn, std::forward<Args>(args)...)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
}

}  // namespace mpb::bench

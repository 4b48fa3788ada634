// mpbench bench [SPEC.json] [--threads N] [--json]
// Runs an experiment (by default a built-in sample of the paper's sweep) and prints the medians
// of every stage per planner and the throughput in trials per second.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "cli/command.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/experiment/runner.hpp"
#include "mpbench/frontend/registry.hpp"

namespace {

using json = nlohmann::json;

json sample_spec() {
  std::vector<std::string> frontends;
  for (const auto& name : mpb::frontend_names())
    if (name != "astar") frontends.push_back(name);
  return {{"name", "bench"},
          {"seed", 2024},
          {"maps",
           {{{"kind", "maze"}, {"count", 4}, {"params", {{"p", {0.0, 1.0}}}}},
            {{"kind", "obstacle"}, {"count", 4}}}},
          {"problems_per_map", 1},
          {"frontends", frontends},
          {"backends", mpb::backend_names()},
          {"budget_ms", 200}};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

MPB_COMMAND(bench,
            "run a benchmark experiment; medians per stage and trials/s (--threads, --json)") {
  const auto path = args.positional();
  const int threads = static_cast<int>(args.integer("threads", 0));
  const bool as_json = args.flag("json");
  args.finish();
  auto spec = mpb::parse_experiment_spec(sample_spec());
  if (path) {
    std::ifstream in(*path);
    if (!in) {
      std::cerr << "mpbench bench: cannot read '" << *path << "'\n";
      return 1;
    }
    std::stringstream text;
    text << in.rdbuf();
    spec = mpb::parse_experiment_spec_text(text.str());
  }
  if (!spec) {
    std::cerr << "mpbench bench: " << spec.error().message << "\n";
    return 1;
  }

  // stage -> planner -> samples (ms)
  std::map<std::string, std::map<std::string, std::vector<double>>> samples;
  size_t trials = 0, successes = 0;
  mpb::RunOptions options;
  options.threads = threads;
  const mpb::Stopwatch clock;
  mpb::run_experiment(*spec, options, [&](const mpb::TrialResult& result) {
    const mpb::TrialRecord& r = result.record;
    ++trials;
    successes += r.success;
    if (r.backend_index == 0 && r.frontend_ms)
      samples["frontend_ms"][r.frontend + "/" + r.map_kind].push_back(*r.frontend_ms);
    if (r.backend_index == 0 && r.corridor_ms)
      samples["corridor_ms"]["corridor"].push_back(*r.corridor_ms);
    if (r.backend_ms) samples["backend_ms"][r.backend + "/" + r.map_kind].push_back(*r.backend_ms);
  });
  const double seconds = clock.elapsed_ms() / 1000.0;

  json report{{"trials", trials},
              {"successes", successes},
              {"seconds", seconds},
              {"trials_per_second", seconds > 0 ? trials / seconds : 0.0},
              {"medians_ms", json::object()}};
  for (const auto& [stage, per] : samples)
    for (const auto& [name, v] : per)
      report["medians_ms"][stage][name] = {{"median", median(v)}, {"n", v.size()}};
  if (as_json) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  std::printf("%zu trials (%zu successful) in %.1f s: %.2f trials/s\n", trials, successes, seconds,
              report["trials_per_second"].get<double>());
  for (const auto& [stage, per] : samples) {
    std::printf("\n%s (median over runs)\n", stage.c_str());
    for (const auto& [name, v] : per)
      std::printf("  %-24s %9.2f ms   n=%zu\n", name.c_str(), median(v), v.size());
  }
  return 0;
}

// mpbench demo [--out demo-results.jsonl] [--threads N]
// A small built-in experiment end to end: two maze and two obstacle maps, every front-end with
// every back-end, the paper's budgets; then the paper's tables.
#include <iostream>

#include "cli/command.hpp"
#include "cli/run_to_file.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/db/summary.hpp"
#include "mpbench/experiment/jsonl.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/summary.hpp"
#include "mpbench/frontend/registry.hpp"

namespace {

nlohmann::json demo_spec() {
  std::vector<std::string> frontends;
  for (const auto& name : mpb::frontend_names())
    if (name != "astar") frontends.push_back(name);  // A* is the reference, not a contender
  return {{"name", "demo"},
          {"seed", 7},
          {"maps",
           {{{"kind", "maze"}, {"count", 2}, {"params", {{"p", {0.1, 0.5}}}}},
            {{"kind", "obstacle"}, {"count", 2}}}},
          {"problems_per_map", 1},
          {"frontends", frontends},
          {"backends", mpb::backend_names()},
          {"budget_ms", 200}};
}

}  // namespace

MPB_COMMAND(demo, "run a small built-in experiment end to end and print its tables") {
  mpb::cli::RunToFileOptions options;
  options.out = args.option_or("out", "demo-results.jsonl");
  options.threads = static_cast<int>(args.integer("threads", 0));
  const bool print_spec = args.flag("print-spec");
  args.finish();
  const nlohmann::json j = demo_spec();
  if (print_spec) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  auto spec = mpb::parse_experiment_spec(j);
  if (!spec) {
    std::cerr << "mpbench demo: built-in spec rejected: " << spec.error().message << "\n";
    return 1;
  }
  const int code = mpb::cli::run_to_file(*spec, options);
  if (code != 0) return code;
  auto records = mpb::read_records(options.out);
  if (!records) {
    std::cerr << "mpbench demo: " << records.error().message << "\n";
    return 1;
  }
  std::cout << mpb::format_summary_text(mpb::db::summarize_records(*records));
  return 0;
}

// mpbench run SPEC.json --out results.jsonl [--threads N] [--shard k/N] [--quiet]
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "cli/run_to_file.hpp"
#include "mpbench/experiment/spec.hpp"

MPB_COMMAND(run,
            "run an experiment spec; one JSON line per trial (--out, --threads, --shard k/N)") {
  const std::string spec_path = args.required_positional("experiment spec (SPEC.json)");
  mpb::cli::RunToFileOptions options;
  options.out = args.required("out");
  options.threads = static_cast<int>(args.integer("threads", 0));
  if (auto shard = args.option("shard")) options.shard = mpb::cli::parse_shard(*shard);
  options.quiet = args.flag("quiet");
  args.finish();
  if (options.threads < 0) throw mpb::cli::UsageError("--threads must be >= 0");

  std::ifstream in(spec_path);
  if (!in) {
    std::cerr << "mpbench run: cannot read '" << spec_path << "'\n";
    return 1;
  }
  std::stringstream text;
  text << in.rdbuf();
  auto spec = mpb::parse_experiment_spec_text(text.str());
  if (!spec) {
    std::cerr << "mpbench run: " << spec_path << ": " << spec.error().message << "\n";
    return 1;
  }
  return mpb::cli::run_to_file(*spec, options);
}

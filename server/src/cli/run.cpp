// mpbench run SPEC.json --out results.jsonl [--threads N] [--shard k/N] [--quiet] [--db FILE]
//   [--artifacts]
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/command.hpp"
#include "cli/planners_option.hpp"
#include "cli/run_to_file.hpp"
#include "mpbench/db/stored_maps.hpp"
#include "mpbench/experiment/spec.hpp"

MPB_COMMAND(run,
            "run an experiment spec; one JSON line per trial (--out, --threads, --shard k/N, "
            "--db FILE for maps of kind \"db\", --artifacts: paths and trajectories in each "
            "line, --planners FILE for external planners)") {
  mpb::cli::load_planners_option(args);
  const std::string spec_path = args.required_positional("experiment spec (SPEC.json)");
  mpb::cli::RunToFileOptions options;
  options.out = args.required("out");
  options.threads = static_cast<int>(args.integer("threads", 0));
  if (auto shard = args.option("shard")) options.shard = mpb::cli::parse_shard(*shard);
  options.quiet = args.flag("quiet");
  options.artifacts = args.flag("artifacts");
  const auto db_path = args.option("db");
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
  for (size_t s = 0; s < spec->maps.size() && !db_path; ++s)
    if (spec->maps[s].kind == "db") {
      std::cerr << "mpbench run: " << spec_path << ": maps[" << s
                << "] uses maps of a results database: pass --db FILE\n";
      return 1;
    }
  // Opened only when asked for, and never created: a typo must not start an empty database.
  std::unique_ptr<mpb::db::Database> database;
  if (db_path) {
    if (!std::filesystem::is_regular_file(*db_path)) {
      std::cerr << "mpbench run: no database at '" << *db_path << "'\n";
      return 1;
    }
    database = std::make_unique<mpb::db::Database>(*db_path);
    if (auto bad = mpb::db::check_stored_maps(*database, *spec)) {
      std::cerr << "mpbench run: " << spec_path << ": " << *bad << "\n";
      return 1;
    }
    options.load_stored = mpb::db::stored_map_loader(*database);
  }
  return mpb::cli::run_to_file(*spec, options);
}

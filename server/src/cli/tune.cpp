// mpbench tune: Optuna TPE tuning of a front-end's parameters (docs/frontends.md, "Tuning"). The
// study itself is scripts/tune.py (the one implementation of the search space, objective and
// held-out comparison); this command finds it beside the executable, checks the command line
// and runs it with this mpbench and the operator's planners file.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "api/studies_runner.hpp"
#include "cli/command.hpp"

MPB_COMMAND(tune,
            "tune a front-end's parameters with Optuna TPE: SPEC --planner NAME --param P[=lo:hi] "
            "... [--trials N] [--seed S] [--held-out SPEC] [--out STUDY.json] [--planners FILE]") {
  // argv[0]: the script, run by its #!/usr/bin/python3 line (Debian's python3-optuna lives in
  // the system Python, which a `python3` first on PATH, e.g. pyenv's, may not have).
  std::vector<std::string> argv = {"", "--mpbench", ""};
  argv.push_back("--spec");
  argv.push_back(args.required_positional("tuning spec (SPEC.json)"));
  argv.push_back("--planner");
  argv.push_back(args.required("planner"));
  const auto params = args.options("param");
  if (params.empty())
    throw mpb::cli::UsageError("--param NAME[=lo:hi[:log]] is needed at least once");
  for (const auto& p : params) {
    argv.push_back("--param");
    argv.push_back(p);
  }
  for (const char* option : {"held-out", "stage", "fixed", "storage", "out", "planners"})
    if (auto v = args.option(option)) {
      argv.push_back(std::string("--") + option);
      argv.push_back(*v);
    }
  const long long trials = args.integer("trials", 30);
  const long long seed = args.integer("seed", 1);
  const long long threads = args.integer("threads", 2);
  args.finish();
  if (trials < 1 || trials > 10000) throw mpb::cli::UsageError("--trials must be in [1, 10000]");
  if (seed < 0) throw mpb::cli::UsageError("--seed must be >= 0");
  if (threads < 1 || threads > 256) throw mpb::cli::UsageError("--threads must be in [1, 256]");
  for (const auto& [flag, value] :
       {std::pair{"--trials", trials}, {"--seed", seed}, {"--threads", threads}}) {
    argv.push_back(flag);
    argv.push_back(std::to_string(value));
  }
  argv[0] = mpb::server::find_tune_script();
  if (argv[0].empty()) {
    std::cerr << "mpbench tune: scripts/tune.py not found beside the executable "
                 "(set MPBENCH_TUNE_SCRIPT)\n";
    return 1;
  }
  std::error_code ec;
  argv[2] = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  ::execv(raw[0], raw.data());
  std::cerr << "mpbench tune: cannot run " << argv[0] << ": " << std::strerror(errno) << "\n";
  return 1;
}

#pragma once
// Shared by `run` and `demo`: run a parsed spec into a JSONL file with a progress bar on a
// terminal and a clean stop on Ctrl-C.
#include <string>

#include "mpbench/experiment/runner.hpp"

namespace mpb::cli {

struct RunToFileOptions {
  std::string out;
  int threads = 0;
  Shard shard;
  bool quiet = false;
  // Each line also carries its artifacts (paths, corridor, trajectory, flown path) deflated,
  // for `mpbench import` on a cluster's shards (key "artifacts_deflated").
  bool artifacts = false;
  StoredMapLoader load_stored;  // map sets of kind "db" (run --db FILE)
};

// Returns the exit code: 0 when every trial ran, 130 when stopped by Ctrl-C (finished lines
// are in the file), 1 when the output could not be written.
int run_to_file(const ExperimentSpec& spec, const RunToFileOptions& options);

// "k/N" with 1 <= k <= N.
Shard parse_shard(const std::string& text);

}  // namespace mpb::cli

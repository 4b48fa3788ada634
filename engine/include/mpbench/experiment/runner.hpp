#pragma once
// Runs an experiment's tasks on a thread pool and hands each finished task's trials to a sink
// in task order, so the output is the same whatever the thread count.
#include <atomic>
#include <functional>
#include <vector>

#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/trial.hpp"

namespace mpb {

struct Shard {
  int index = 1;  // 1-based, as in --shard k/N
  int count = 1;
};

struct RunProgress {
  size_t done_trials = 0;
  size_t total_trials = 0;
  double elapsed_s = 0;
};

struct RunOptions {
  int threads = 0;  // 0: spec.threads, then hardware concurrency
  Shard shard;
  const std::atomic<bool>* stop = nullptr;              // set to stop after the tasks in flight
  std::function<void(const RunProgress&)> on_progress;  // called from one thread at a time
  StoredMapLoader load_stored;  // for map sets of kind "db"; called from worker threads
};

// The tasks of one shard: task i of expand_tasks() belongs to shard (i mod N) + 1.
std::vector<TaskKey> shard_tasks(const ExperimentSpec& spec, const Shard& shard);

// Calls `sink` with every trial of every finished task, in task order. Returns the number of
// trials delivered (fewer than planned when stopped).
size_t run_experiment(const ExperimentSpec& spec, const RunOptions& options,
                      const std::function<void(const TrialResult&)>& sink);

}  // namespace mpb

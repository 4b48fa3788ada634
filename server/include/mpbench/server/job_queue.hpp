#pragma once
// The persistent job queue: experiments are stored with their tasks in the database; worker
// threads lease tasks, hand each to a task worker process (prepare_map, run_trial in a process of
// its own) and commit the task's trials, artifacts and done state in one transaction. A task
// that crashes or hangs its process fails alone. See docs/server.md, "Queue" and "Task workers".
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/server/config.hpp"
#include "mpbench/server/event_hub.hpp"

namespace mpb {
struct ExperimentSpec;
}  // namespace mpb

namespace mpb::server {

struct QueueOptions {
  int workers = 1;
  int lease_seconds = 3600;
  // A task whose worker process dies (crash, memory) is re-run; after `tasks.attempts` it is
  // failed with the reason, and a map whose preparation kills a worker that often is given up.
  // A task may use its front-end's wall budget plus `tasks.stage_cpu_s` CPU seconds per stage
  // (the map's preparation and the front-end, then each back-end with its simulation).
  TaskLimits tasks;
  // argv of a task worker process (`mpbench worker --db FILE ...`, with `limits` as flags).
  std::vector<std::string> worker_command;
  AdmissionLimits limits;  // specs are admitted (and their stored maps loaded) against these
};

class JobQueue {
 public:
  JobQueue(db::Database& db, EventHub& events, QueueOptions options);
  ~JobQueue();

  // Re-queues tasks a crash left running, then starts the workers.
  void start();
  // Stops the tasks in flight at once (their worker processes are killed; the tasks go back to
  // queued and run again on the next start) and joins the workers.
  void stop();

  // Parses and stores a spec, expands its tasks (one transaction); returns the experiment id.
  // Throws ApiError(unprocessable) with the parser's message for a bad spec.
  int64_t submit(const nlohmann::json& spec, const std::string& owner);
  // Cancels the remaining tasks and kills the running ones; throws ApiError(not_found/conflict).
  void cancel(int64_t experiment_id);
  void remove(int64_t experiment_id);

  int workers() const { return options_.workers; }
  // For /api/health, which must not query: queued and running tasks of every experiment, and the
  // workers of this server that hold a running task (`busy`), from one snapshot. This server's
  // task state changes update them together with their database write, so a leased task is
  // running (not queued) from the moment its worker is busy; a recount from the database (on
  // submit, cancel and delete, and at most every second by idle workers) adds what other
  // processes sharing the file changed. Alone on its file: running == busy at every moment,
  // except while a cancelled or deleted task's worker is being stopped.
  struct Counts {
    int64_t queued = 0, running = 0;
    int busy = 0;
  };
  Counts counts() const;
  // Of the busy workers, those whose process has its map and runs the trial (for /api/health).
  int planning() const;

 private:
  struct Worker;
  struct Job;
  struct Lease;
  void worker_loop(Worker& worker, int index);
  bool run_one(Worker& worker, const std::string& owner);
  void commit(const Lease& lease, const nlohmann::json& response);
  // Puts the leased task back in the queue (`count_attempt`: the attempt it used stays counted).
  void requeue(const Lease& lease, const std::string& why, bool count_attempt);
  // A task whose worker died, timed out or threw: re-run, or failed when `final` (no retry can
  // help) or out of attempts. A death while preparing a map counts against the map instead.
  void settle_failure(const Lease& lease, bool preparing_map, const std::string& why, bool final);
  // The experiment's final status once nothing is queued or running; true when it changed.
  bool finish_if_complete(db::Connection& c, int64_t experiment_id);
  std::shared_ptr<const Job> job_for(int64_t experiment_id);
  std::optional<std::string> given_up_map(int64_t experiment_id, int map_index);
  void kill_running(int64_t experiment_id);  // 0: every experiment
  double cpu_limit_s(const ExperimentSpec& spec) const;
  void publish_progress(int64_t experiment_id, bool force);
  void publish_experiment(int64_t experiment_id);
  void forget(int64_t experiment_id);
  // With transition_mutex_ held: the counts from the database (busy is this server's own).
  void recount_locked();
  void recount(bool now);
  // With transition_mutex_ held: the worker's task left `running` (requeued: back to queued), or
  // (changed false) someone else already moved it; no-op when the worker holds no lease.
  void release_locked(Worker& worker, bool changed, bool requeued);
  void release(Worker& worker, bool changed, bool requeued);

  db::Database& db_;
  EventHub& events_;
  QueueOptions options_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;

  std::mutex cache_mutex_;
  std::map<int64_t, std::shared_ptr<const Job>> jobs_;
  std::map<std::pair<int64_t, int>, std::pair<int, std::string>> map_deaths_;  // count, reason
  std::map<int64_t, std::chrono::steady_clock::time_point> last_progress_;
  // Every change of task states by this server, and every recount, holds transition_mutex_ over
  // its database write and its update of tally_; tally_mutex_ guards only tally_'s copy, so
  // /api/health never waits for the database.
  std::mutex transition_mutex_;
  mutable std::mutex tally_mutex_;
  Counts tally_;
  std::atomic<int64_t> counted_at_ms_{0};
};

}  // namespace mpb::server

#pragma once
// Trial tasks: the persistent job queue. A task = (map, problem, front-end) of an experiment;
// running it yields one trial per back-end. States: queued -> running -> done, or cancelled, or
// failed (its worker died on every attempt, or the engine threw: `error` says why).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct TaskRow {
  int64_t id = 0;
  int64_t experiment_id = 0;
  int task_index = 0;
  int map_index = 0;
  int problem_index = 0;
  int frontend_index = 0;
  std::string state = "queued";
  int attempts = 0;
  std::string lease_owner;
  std::string error;  // why it failed, or why its last attempt ended (a requeued task)
};

struct TaskCounts {
  int64_t queued = 0, running = 0, done = 0, cancelled = 0, failed = 0;
  int64_t total() const { return queued + running + done + cancelled + failed; }
};

// Appends tasks (task_index = position) in state queued.
void insert_tasks(Connection& c, int64_t experiment_id, const std::vector<TaskRow>& tasks);
// Takes the oldest queued task of the oldest unfinished experiment (FIFO across experiments):
// state running, attempts + 1, lease owner and expiry set. nullopt when the queue is empty.
std::optional<TaskRow> lease_task(Connection& c, const std::string& owner, int lease_seconds);
// True when the task was still running under `owner` and is now done (false: it was cancelled
// or re-leased meanwhile, and the caller must drop its results).
bool complete_task(Connection& c, int64_t task_id, const std::string& owner);
// The task was running under `owner`: it becomes failed with `reason` (false: it was cancelled
// or re-leased meanwhile).
bool fail_task(Connection& c, int64_t task_id, const std::string& owner, const std::string& reason);
// The task was running under `owner`: it goes back to queued, keeping `reason` for the record.
// Without `count_attempt` the lease is not counted (the server stopped, not the task's fault).
bool requeue_task(Connection& c, int64_t task_id, const std::string& owner,
                  const std::string& reason, bool count_attempt);
// The experiment's first failed task (lowest task index), if any.
std::optional<TaskRow> first_failed_task(Connection& c, int64_t experiment_id);
// After a crash: every running task goes back to queued; returns how many.
int requeue_running(Connection& c);
// Tasks whose lease expired (a worker of another process died) go back to queued.
int requeue_expired(Connection& c);
// Queued and running tasks of the experiment become cancelled; returns how many.
int cancel_tasks(Connection& c, int64_t experiment_id);
TaskCounts count_tasks(Connection& c, int64_t experiment_id);
// Global counts (for /api/health).
TaskCounts count_all_tasks(Connection& c);
std::optional<TaskRow> get_task(Connection& c, int64_t task_id);

}  // namespace mpb::db

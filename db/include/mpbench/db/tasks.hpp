#pragma once
// Trial tasks: the persistent job queue. A task = (map, problem, front-end) of an experiment;
// running it yields one trial per back-end. States: queued -> running -> done, or cancelled.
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
};

struct TaskCounts {
  int64_t queued = 0, running = 0, done = 0, cancelled = 0;
  int64_t total() const { return queued + running + done + cancelled; }
};

// Appends tasks (task_index = position) in state queued.
void insert_tasks(Connection& c, int64_t experiment_id, const std::vector<TaskRow>& tasks);
// Takes the oldest queued task of the oldest unfinished experiment (FIFO across experiments):
// state running, attempts + 1, lease owner and expiry set. nullopt when the queue is empty.
std::optional<TaskRow> lease_task(Connection& c, const std::string& owner, int lease_seconds);
// True when the task was still running under `owner` and is now done (false: it was cancelled
// or re-leased meanwhile, and the caller must drop its results).
bool complete_task(Connection& c, int64_t task_id, const std::string& owner);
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

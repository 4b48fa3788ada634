#pragma once
// One task worker process as the job queue sees it (docs/server.md, "Task workers"): started on
// first use, sent one task at a time, restarted after it dies. run() waits for the answer under
// a wall-clock limit; kill() (from another thread: cancel, shutdown) ends the task at once.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/child_process.hpp"

namespace mpb::server {

struct TaskOutcome {
  enum class Kind {
    answered,   // the worker answered: `response` holds {"ok": ...}
    died,       // the worker died (crash, CPU or memory limit, OOM killer): `reason` says how
    timed_out,  // past the wall-clock limit; the worker was killed
    killed,     // kill() was called (cancel, delete, shutdown)
    no_worker,  // the worker could not be started: `reason`
  };
  Kind kind = Kind::no_worker;
  nlohmann::json response;
  std::string reason;
  bool preparing_map = false;   // the worker died after announcing a map preparation
  bool over_cpu_limit = false;  // it died of SIGXCPU: the task used up its CPU time
};

class TaskProcess {
 public:
  // command[0] is the executable (e.g. /proc/self/exe), then its arguments; the process is
  // named "mpbench" (argv[0]).
  explicit TaskProcess(std::vector<std::string> argv);
  ~TaskProcess();
  TaskProcess(const TaskProcess&) = delete;
  TaskProcess& operator=(const TaskProcess&) = delete;

  // Call before deciding to run a task: forgets an earlier kill(). A kill() after arm() makes
  // the next run() return `killed` at once, or stops the task it is running.
  void arm();
  TaskOutcome run(const nlohmann::json& request, std::chrono::duration<double> wall_limit);
  // Thread-safe (cancel, delete and shutdown come from other threads). SIGKILLs the worker only
  // while it runs a task, so an idle worker and the next task are never hit by a late kill.
  void kill();
  // Experiments whose spec this worker has been sent (empty after a restart).
  bool knows(int64_t experiment) const { return known_.count(experiment) > 0; }
  void learned(int64_t experiment) { known_.insert(experiment); }
  pid_t pid() const;
  // The worker has its map and runs the task's trial ({"phase":"task"}): a death from now on is
  // the task's. False again once run() returns (before the process is reaped).
  bool planning() const { return planning_.load(); }

 private:
  bool start(std::string& why);
  // Reaps the worker; how it ended, and whether it was its CPU limit.
  std::string reap(bool* over_cpu_limit = nullptr);
  void stop_running();

  std::vector<std::string> argv_;
  ChildProcess child_;
  mutable std::mutex mutex_;  // aborted_, running_ (kill() comes from other threads)
  bool aborted_ = false;
  bool running_ = false;  // while set, the child is not reaped: kill() may signal its pid
  std::atomic<bool> planning_{false};
  std::set<int64_t> known_;
};

}  // namespace mpb::server

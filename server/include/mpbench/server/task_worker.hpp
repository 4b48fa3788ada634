#pragma once
// The task worker process (`mpbench worker`, started by the job queue, never by hand): reads
// task requests from `in_fd`, prepares maps (cached), runs each task through the engine and
// writes its trials to `out_fd` (server/src/api/task_protocol.hpp). A crash, a runaway
// allocation or a task past its CPU limit ends this process only; the queue notices, records the
// attempt and starts another (docs/server.md, "Task workers").
#include <cstddef>
#include <string>

#include "mpbench/core/limits.hpp"

namespace mpb::server {

struct TaskWorkerOptions {
  std::string db_path;     // map sets of kind "db" are read from here (opened on first use)
  size_t memory_mb = 0;    // address-space limit (RLIMIT_AS); 0: none
  int nice = 10;           // CPU priority below the HTTP server's
  AdmissionLimits limits;  // the server's: specs are parsed and stored maps admitted under them
  int in_fd = 0;
  int out_fd = 1;
};

// Serves requests until `in_fd` closes; returns the process exit status.
int run_task_worker(const TaskWorkerOptions& options);

}  // namespace mpb::server

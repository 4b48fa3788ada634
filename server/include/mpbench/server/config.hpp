#pragma once
// What `mpbench serve` is configured with (docs/server.md, "Configuration").
#include <cstddef>
#include <string>
#include <vector>

#include "mpbench/core/limits.hpp"

namespace mpb::server {

// Connections (docs/server.md, "Connections"): threads serve requests, not connections.
struct HttpLimits {
  int threads = 32;                   // requests served at the same time
  int max_connections = 1024;         // open connections; one more is answered 503 and closed
  int backlog = 1024;                 // listen(2) queue (httplib 0.11 hard-codes 5)
  double head_timeout_s = 10;         // request line + headers must arrive within this (408)
  double idle_timeout_s = 5;          // a keep-alive connection without a new request is closed
  double body_timeout_s = 120;        // a request body must arrive within this
  double io_timeout_s = 5;            // one read or write of a request may wait this long
  double response_timeout_s = 600;    // writing a response (after the body) may take this long
  size_t max_head_bytes = 64u << 10;  // request line + headers (431)
  size_t max_body_bytes = 64u << 20;  // per request, after chunked/gzip decoding (413)
  int keep_alive_requests = 1000;     // requests per connection
};

// Task workers (docs/server.md, "Task workers"): each job-queue worker runs its tasks in a
// process of its own, `mpbench worker --db FILE`.
struct TaskLimits {
  int attempts = 3;          // a task whose worker process dies is run at most this often
  double stage_cpu_s = 120;  // CPU s per stage of a task (+ its wall budget); 0: no limit
  double wall_per_cpu = 10;  // wall-clock limit = this x the CPU limit + 1 h
  size_t memory_mb = 8192;   // address space of a worker process; 0: no limit
  int nice = 10;             // workers run below the HTTP threads' CPU priority
};
// The engine's defaults, with at most 1,000,000 trials per submitted experiment (--max-trials).
inline AdmissionLimits server_default_limits() {
  AdmissionLimits l;
  l.max_trials = 1'000'000;
  return l;
}

struct ServerConfig {
  std::string db_path;
  std::string host = "127.0.0.1";   // loopback unless told otherwise: the lab opts in to exposure
  int port = 8080;                  // 0: any free port (tests)
  int workers = 0;                  // job-queue threads; 0: one per core
  std::vector<std::string> tokens;  // non-empty: writes need "Authorization: Bearer <token>"
  bool private_reads = false;       // reads need a token too
  std::string web_root;             // static files; empty: no dashboard
  HttpLimits http;
  size_t max_event_streams = 256;  // open GET /api/events streams; beyond: 503
  int lease_seconds = 3600;        // a task lease outlives any single task by far
  TaskLimits tasks;
  std::string task_worker_exe = "/proc/self/exe";  // the worker processes' executable (mpbench)
  std::string planners_file;  // external planners (--planners), passed on to the workers
  // What one request, upload or experiment may ask for (--max-grid-cells, ...; docs/maps.md).
  AdmissionLimits limits = server_default_limits();
};

// Tokens from a file: one per line, surrounding whitespace trimmed, blank lines and '#'
// comments skipped. Throws std::runtime_error when the file is unreadable or holds none.
std::vector<std::string> read_token_file(const std::string& path);

// The dashboard folder when --web is not given: the first of <exe dir>/../web,
// <exe dir>/web, ./web that holds index.html (the build puts mpbench in build*/ beside web/).
std::string default_web_root(const std::string& argv0);

}  // namespace mpb::server

#pragma once
// What `mpbench serve` is configured with (docs/server.md, "Configuration").
#include <cstddef>
#include <string>
#include <vector>

namespace mpb::server {

struct ServerConfig {
  std::string db_path;
  std::string host = "127.0.0.1";   // loopback unless told otherwise: the lab opts in to exposure
  int port = 8080;                  // 0: any free port (tests)
  int workers = 0;                  // job-queue threads; 0: one per core
  std::vector<std::string> tokens;  // non-empty: writes need "Authorization: Bearer <token>"
  bool private_reads = false;       // reads need a token too
  std::string web_root;             // static files; empty: no dashboard
  size_t max_body_bytes = 64u << 20;
  int http_threads = 16;           // httplib's pool; SSE clients hold one each
  int lease_seconds = 3600;        // a task lease outlives any single task by far
  long long max_trials = 1000000;  // per submitted experiment
};

// Tokens from a file: one per line, surrounding whitespace trimmed, blank lines and '#'
// comments skipped. Throws std::runtime_error when the file is unreadable or holds none.
std::vector<std::string> read_token_file(const std::string& path);

// The dashboard folder when --web is not given: the first of <exe dir>/../web,
// <exe dir>/web, ./web that holds index.html (the build puts mpbench in build*/ beside web/).
std::string default_web_root(const std::string& argv0);

}  // namespace mpb::server

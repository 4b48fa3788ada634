#pragma once
// The HTTP server: routes (docs/api.md), token checks, static files, the job queue and the
// event hub over one database. httplib stays behind a pimpl.
#include <memory>

#include "mpbench/db/database.hpp"
#include "mpbench/server/config.hpp"

namespace mpb::server {

class Server {
 public:
  explicit Server(ServerConfig config);
  ~Server();

  // Binds host:port (port 0: a free one) and starts the queue; returns the bound port.
  // Throws std::runtime_error when the address is taken.
  int bind();
  // Serves until stop(); call after bind().
  void run();
  // Thread-safe and idempotent: stops accepting, ends event streams, lets workers finish.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpb::server

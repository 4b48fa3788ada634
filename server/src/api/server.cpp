#include "mpbench/server/server.hpp"

#include <stdexcept>

#include "app.hpp"
#include "http_server.hpp"

namespace mpb::server {

namespace {

QueueOptions queue_options(const ServerConfig& c) {
  QueueOptions q;
  q.workers = c.workers;
  q.lease_seconds = c.lease_seconds;
  q.max_trials = c.max_trials;
  q.tasks = c.tasks;
  q.worker_command = {c.task_worker_exe,
                      "worker",
                      "--db",
                      c.db_path,
                      "--memory-mb",
                      std::to_string(c.tasks.memory_mb),
                      "--nice",
                      std::to_string(c.tasks.nice)};
  return q;
}

EventHubOptions event_options(const ServerConfig& c) {
  EventHubOptions o;
  o.max_streams = c.max_event_streams;
  return o;
}

}  // namespace

struct Server::Impl {
  explicit Impl(ServerConfig c)
      : db(c.db_path),
        events(event_options(c)),
        queue(db, events, queue_options(c)),
        http(c.http),
        app{std::move(c), db, queue, events, http, ResponseCache(1024), {}} {}

  db::Database db;
  EventHub events;
  JobQueue queue;
  HttpServer http;
  App app;
  std::mutex stop_mutex;
  bool stopped = false;
};

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  register_routes(impl_->http, impl_->app);
  // Probes are answered by the poller, so a busy request pool never makes the server look dead.
  impl_->http.answer_on_poller("/api/health", [app = &impl_->app] { return health_body(*app); });
}

Server::~Server() {
  stop();
}

int Server::bind() {
  const auto& c = impl_->app.config;
  const int port = impl_->http.bind(c.host, c.port);
  if (port < 0)
    throw std::runtime_error("cannot listen on " + c.host + ":" + std::to_string(c.port) +
                             " (address in use or not available)");
  impl_->queue.start();
  return port;
}

void Server::run() {
  impl_->http.run();
}

void Server::stop() {
  std::lock_guard<std::mutex> lock(impl_->stop_mutex);
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->app.stopping = true;
  impl_->events.close();
  impl_->http.stop();
  impl_->queue.stop();
}

}  // namespace mpb::server

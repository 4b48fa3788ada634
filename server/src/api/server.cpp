#include "mpbench/server/server.hpp"

#include <stdexcept>

#include "app.hpp"

namespace mpb::server {

struct Server::Impl {
  explicit Impl(ServerConfig c)
      : db(c.db_path),
        queue(db, events, QueueOptions{c.workers, c.lease_seconds, c.max_trials}),
        app{std::move(c), db, queue, events, ResponseCache(1024), {}} {}

  db::Database db;
  EventHub events;
  JobQueue queue;
  App app;
  httplib::Server http;
  std::mutex stop_mutex;
  bool stopped = false;
};

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  auto& http = impl_->http;
  const int threads = std::max(4, impl_->app.config.http_threads);
  http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  http.set_payload_max_length(impl_->app.config.max_body_bytes);
  http.set_keep_alive_max_count(1000);
  // httplib writes headers and body separately; with Nagle's algorithm a small response then
  // waits for the client's delayed ACK (~40 ms). Latency matters more than packet count here.
  http.set_tcp_nodelay(true);
  register_routes(http, impl_->app);
}

Server::~Server() {
  stop();
}

int Server::bind() {
  const auto& c = impl_->app.config;
  int port = c.port;
  if (port == 0) {
    port = impl_->http.bind_to_any_port(c.host);
  } else if (!impl_->http.bind_to_port(c.host, port)) {
    port = -1;
  }
  if (port < 0)
    throw std::runtime_error("cannot listen on " + c.host + ":" + std::to_string(c.port) +
                             " (address in use or not available)");
  impl_->queue.start();
  return port;
}

void Server::run() {
  impl_->http.listen_after_bind();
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

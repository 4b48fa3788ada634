#include "mpbench/server/server.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "answer_warmer.hpp"
#include "app.hpp"
#include "http_server.hpp"
#include "mpbench/core/limit_fields.hpp"
#include "studies_runner.hpp"

namespace mpb::server {

namespace {

void raise_descriptor_limit(rlim_t wanted) {
  rlimit r{};
  if (::getrlimit(RLIMIT_NOFILE, &r) != 0 || r.rlim_cur >= wanted) return;
  r.rlim_cur = r.rlim_max == RLIM_INFINITY ? wanted : std::min(wanted, r.rlim_max);
  ::setrlimit(RLIMIT_NOFILE, &r);
  if (r.rlim_cur < wanted)
    std::fprintf(stderr,
                 "mpbench serve: only %llu file descriptors allowed (ulimit -n); %llu would "
                 "cover every connection and stream\n",
                 static_cast<unsigned long long>(r.rlim_cur),
                 static_cast<unsigned long long>(wanted));
}

QueueOptions queue_options(const ServerConfig& c) {
  QueueOptions q;
  q.workers = c.workers;
  q.lease_seconds = c.lease_seconds;
  q.limits = c.limits;
  q.tasks = c.tasks;
  q.worker_command = {c.task_worker_exe,
                      "worker",
                      "--db",
                      c.db_path,
                      "--memory-mb",
                      std::to_string(c.tasks.memory_mb),
                      "--nice",
                      std::to_string(c.tasks.nice)};
  if (!c.planners_file.empty()) {
    q.worker_command.push_back("--planners");
    q.worker_command.push_back(c.planners_file);
  }
  // The workers parse the stored specs and admit stored maps under the server's limits.
  for (auto& arg : admission_limit_args(c.limits)) q.worker_command.push_back(std::move(arg));
  return q;
}

StudyOptions study_options(const ServerConfig& c) {
  StudyOptions s;
  // Run by its #!/usr/bin/python3 line: Debian's python3-optuna lives in the system Python.
  s.child_command = {find_tune_script(), "--serve"};
  s.limits = c.limits;
  return s;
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
        studies(db, queue, events, study_options(c)),
        http(c.http),
        app{std::move(c), db, queue, studies, events, http, ResponseCache(1024), {}} {}

  db::Database db;
  EventHub events;
  JobQueue queue;
  StudyRunner studies;
  HttpServer http;
  App app;
  AnswerWarmer warmer{app};  // last: stopped and gone before what it uses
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
  // Every connection, event stream and worker pipe is a descriptor; Debian's default soft limit
  // (1024) is below --max-connections, so take what the hard limit allows.
  raise_descriptor_limit(static_cast<rlim_t>(c.http.max_connections) + c.max_event_streams +
                         4 * static_cast<rlim_t>(std::max(1, c.workers)) + 256);
  const int port = impl_->http.bind(c.host, c.port);
  if (port < 0)
    throw std::runtime_error("cannot listen on " + c.host + ":" + std::to_string(c.port) +
                             " (address in use or not available)");
  impl_->queue.start();
  impl_->studies.start();
  impl_->warmer.start();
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
  impl_->warmer.stop();
  impl_->events.close();
  impl_->http.stop();
  impl_->studies.stop();  // before the queue: the runner waits on the queue's experiments
  impl_->queue.stop();
}

}  // namespace mpb::server

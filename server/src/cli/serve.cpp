// mpbench serve: the REST API, the job queue and the dashboard over one results database.
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>
#include <type_traits>

#include "cli/command.hpp"
#include "cli/planners_option.hpp"
#include "mpbench/frontend/external.hpp"
#include "cli/limit_flags.hpp"
#include "mpbench/server/server.hpp"

namespace {

template <typename T>
T in_range(mpb::cli::Args& args, const char* name, T fallback, T lo, T hi) {
  double v = 0;
  if constexpr (std::is_integral_v<T>)
    v = static_cast<double>(args.integer(name, static_cast<long long>(fallback)));
  else
    v = args.number(name, static_cast<double>(fallback));
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)))
    throw mpb::cli::UsageError("--" + std::string(name) + " must be in [" + std::to_string(lo) +
                               ", " + std::to_string(hi) + "]");
  return static_cast<T>(v);
}

// Stops the server on SIGINT/SIGTERM. stop() waits for requests in flight; a handler that never
// returns (a parser stuck on a hostile file) must not keep the process alive, so a second signal
// or `grace_s` without the stop completing ends it at once. That is as safe as a crash: every
// write is a transaction and tasks in flight are re-run on the next start (docs/server.md).
void watch_signals(mpb::server::Server& server, const sigset_t& signals, double grace_s) {
  int sig = 0;
  sigwait(&signals, &sig);
  if (sig == SIGUSR1) {  // run() ended by itself: stop quietly
    server.stop();
    return;
  }
  std::cerr << "mpbench serve: stopping (signal " << sig << "), finishing requests in flight\n";
  std::atomic<bool> done{false};
  std::thread stopper([&] {
    server.stop();
    done = true;
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (!done) {
    const timespec slice{0, 50 * 1000 * 1000};
    siginfo_t info;
    const int again = sigtimedwait(&signals, &info, &slice);
    const bool forced = again == SIGINT || again == SIGTERM;
    if (forced || std::chrono::steady_clock::now() > deadline) {
      std::cerr << "mpbench serve: " << (forced ? "second signal" : "grace period over")
                << " with a request still running; exiting now\n";
      std::_Exit(1);
    }
  }
  stopper.join();
}

}  // namespace

MPB_COMMAND(serve,
            "HTTP server: --db FILE --port N [--host H] [--workers K] [--token-file F] "
            "[--private] [--web DIR] [--max-body-mb M] (docs/server.md: every flag)") {
  mpb::server::ServerConfig config;
  config.db_path = args.required("db");
  // The operator's external planners, loaded once here: the API can only name these.
  mpb::cli::load_planners_option(args);
  config.planners_file = mpb::planners_file_path();
  config.port = static_cast<int>(args.integer("port", 8080));
  config.host = args.option_or("host", "127.0.0.1");
  config.workers = static_cast<int>(args.integer("workers", 0));
  config.limits = mpb::cli::admission_limit_flags(args, config.limits);  // --max-grid-cells ...
  const auto token_file = args.option("token-file");
  config.private_reads = args.flag("private");
  const auto web = args.option("web");
  const long long max_body_mb = args.integer("max-body-mb", 64);
  auto& http = config.http;
  http.threads = in_range(args, "http-threads", http.threads, 1, 1024);
  http.max_connections = in_range(args, "max-connections", http.max_connections, 8, 65536);
  http.head_timeout_s = in_range(args, "head-timeout-s", http.head_timeout_s, 0.1, 3600.0);
  http.idle_timeout_s = in_range(args, "idle-timeout-s", http.idle_timeout_s, 0.1, 3600.0);
  http.body_timeout_s = in_range(args, "body-timeout-s", http.body_timeout_s, 0.1, 86400.0);
  config.max_event_streams =
      in_range<size_t>(args, "max-event-streams", config.max_event_streams, 0, 65536);
  const double grace_s = in_range(args, "stop-grace-s", 30.0, 0.0, 86400.0);
  auto& tasks = config.tasks;
  tasks.attempts = in_range(args, "task-attempts", tasks.attempts, 1, 100);
  tasks.stage_cpu_s = in_range(args, "task-stage-cpu-s", tasks.stage_cpu_s, 0.0, 1e6);
  tasks.memory_mb = in_range<size_t>(args, "task-memory-mb", tasks.memory_mb, 0, size_t{1} << 24);
  tasks.nice = in_range(args, "task-nice", tasks.nice, 0, 19);
  args.finish();
  if (config.port < 0 || config.port > 65535)
    throw mpb::cli::UsageError("--port must be in [0, 65535]");
  if (config.workers < 0 || config.workers > 256)
    throw mpb::cli::UsageError("--workers must be in [0, 256] (0: one per core)");
  if (max_body_mb < 1 || max_body_mb > 4096)
    throw mpb::cli::UsageError("--max-body-mb must be in [1, 4096]");
  http.max_body_bytes = static_cast<size_t>(max_body_mb) << 20;
  if (token_file) config.tokens = mpb::server::read_token_file(*token_file);
  if (config.private_reads && config.tokens.empty())
    throw mpb::cli::UsageError("--private needs --token-file (reads would be refused to everyone)");
  config.web_root = web ? *web : mpb::server::default_web_root("mpbench");

  // SIGINT/SIGTERM are taken by one thread with sigwait, never by an arbitrary worker: blocked
  // here, before any thread starts, so every thread inherits the mask. SIGUSR1 is how the main
  // thread wakes that thread when run() ends by itself.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  mpb::server::Server server(config);
  const int port = server.bind();
  std::thread waiter([&] { watch_signals(server, signals, grace_s); });
  std::printf("mpbench: serving http://%s:%d/ (db %s, web %s%s)\n", config.host.c_str(), port,
              config.db_path.c_str(), config.web_root.empty() ? "none" : config.web_root.c_str(),
              config.tokens.empty() ? "" : ", tokens on");
  std::fflush(stdout);
  server.run();
  pthread_kill(waiter.native_handle(), SIGUSR1);
  waiter.join();
  return 0;
}

// mpbench serve: the REST API, the job queue and the dashboard over one results database.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/command.hpp"
#include "mpbench/server/server.hpp"

MPB_COMMAND(serve,
            "HTTP server: --db FILE --port N [--host H] [--workers K] [--token-file F] "
            "[--private] [--web DIR] [--max-body-mb M]") {
  mpb::server::ServerConfig config;
  config.db_path = args.required("db");
  config.port = static_cast<int>(args.integer("port", 8080));
  config.host = args.option_or("host", "127.0.0.1");
  config.workers = static_cast<int>(args.integer("workers", 0));
  const auto token_file = args.option("token-file");
  config.private_reads = args.flag("private");
  const auto web = args.option("web");
  const long long max_body_mb = args.integer("max-body-mb", 64);
  config.http_threads = static_cast<int>(args.integer("http-threads", 16));
  args.finish();
  if (config.port < 0 || config.port > 65535)
    throw mpb::cli::UsageError("--port must be in [0, 65535]");
  if (config.workers < 0 || config.workers > 256)
    throw mpb::cli::UsageError("--workers must be in [0, 256] (0: one per core)");
  if (max_body_mb < 1 || max_body_mb > 4096)
    throw mpb::cli::UsageError("--max-body-mb must be in [1, 4096]");
  config.max_body_bytes = static_cast<size_t>(max_body_mb) << 20;
  if (token_file) config.tokens = mpb::server::read_token_file(*token_file);
  if (config.private_reads && config.tokens.empty())
    throw mpb::cli::UsageError("--private needs --token-file (reads would be refused to everyone)");
  config.web_root = web ? *web : mpb::server::default_web_root("mpbench");

  // SIGINT/SIGTERM are taken by one thread with sigwait, never by an arbitrary worker: blocked
  // here, before any thread starts, so every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  mpb::server::Server server(config);
  const int port = server.bind();
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    std::cerr << "mpbench serve: stopping (signal " << sig << "), finishing tasks in flight\n";
    server.stop();
  });
  std::printf("mpbench: serving http://%s:%d/ (db %s, web %s%s)\n", config.host.c_str(), port,
              config.db_path.c_str(), config.web_root.empty() ? "none" : config.web_root.c_str(),
              config.tokens.empty() ? "" : ", tokens on");
  std::fflush(stdout);
  server.run();
  // run() returns after stop(); if it returned for another reason, release the waiter.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  server.stop();
  return 0;
}

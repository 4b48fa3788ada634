#include "cli/run_to_file.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli/args.hpp"
#include "mpbench/db/compress.hpp"

namespace mpb::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_interrupt(int) {
  if (g_stop.exchange(true)) std::_Exit(130);  // a second Ctrl-C leaves at once
}

void draw_progress(const RunProgress& p) {
  const double rate = p.elapsed_s > 0 ? p.done_trials / p.elapsed_s : 0;
  const double eta = rate > 0 ? (p.total_trials - p.done_trials) / rate : 0;
  const int width = 30;
  const int filled = p.total_trials ? static_cast<int>(width * p.done_trials / p.total_trials) : 0;
  std::string bar(filled, '=');
  if (filled < width) bar += '>' + std::string(width - filled - 1, ' ');
  std::fprintf(stderr, "\r[%s] %zu/%zu trials  %.1f trials/s  ETA %02d:%02d ", bar.c_str(),
               p.done_trials, p.total_trials, rate, static_cast<int>(eta) / 60,
               static_cast<int>(eta) % 60);
  std::fflush(stderr);
}

}  // namespace

Shard parse_shard(const std::string& text) {
  Shard s;
  char extra;
  if (std::sscanf(text.c_str(), "%d/%d%c", &s.index, &s.count, &extra) != 2 || s.count < 1 ||
      s.index < 1 || s.index > s.count)
    throw UsageError("--shard must be k/N with 1 <= k <= N, got '" + text + "'");
  return s;
}

int run_to_file(const ExperimentSpec& spec, const RunToFileOptions& options) {
  std::ofstream out(options.out, std::ios::trunc);
  if (!out) {
    std::cerr << "cannot write '" << options.out << "'\n";
    return 1;
  }
  g_stop = false;
  auto previous = std::signal(SIGINT, on_interrupt);
  const bool tty = !options.quiet && isatty(STDERR_FILENO);

  RunOptions run;
  run.threads = options.threads;
  run.load_stored = options.load_stored;
  run.shard = options.shard;
  run.stop = &g_stop;
  if (tty) run.on_progress = draw_progress;
  const size_t planned = shard_tasks(spec, options.shard).size() * spec.backends.size();
  if (!options.quiet)
    std::cerr << "mpbench: " << spec.name << ": " << planned << " trials"
              << (options.shard.count > 1 ? " (shard " + std::to_string(options.shard.index) + "/" +
                                                std::to_string(options.shard.count) + ")"
                                          : "")
              << " -> " << options.out << "\n";
  bool write_failed = false;
  const size_t done = run_experiment(spec, run, [&](const TrialResult& r) {
    nlohmann::json line = to_json(r.record);
    if (options.artifacts)
      line["artifacts_deflated"] = db::pack_artifacts(artifacts_to_json(r.artifacts));
    out << line.dump() << '\n';
    out.flush();  // every finished line is on disk, whatever happens next
    write_failed = write_failed || !out;
  });
  std::signal(SIGINT, previous);
  if (tty) std::cerr << "\n";
  if (write_failed) {
    std::cerr << "error writing '" << options.out << "'\n";
    return 1;
  }
  if (done < planned) {
    std::cerr << "stopped: " << done << " of " << planned << " trials written\n";
    return 130;
  }
  if (!options.quiet) std::cerr << "done: " << done << " trials\n";
  return 0;
}

}  // namespace mpb::cli

// mpbench reproduce [--scale quick|paper] [--real SCAN] [--out-dir DIR] [--threads N] ...
// Runs the paper's evaluation (section V: maze, obstacle and, given a scan, real maps of
// 20 x 10 x 5 m; the five front-ends x GCOPTER and ALTRO; 0.2 s front-end budget) and writes a
// report with the paper's Tables I and II beside ours (docs/reproduce.md).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/command.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/db/summary.hpp"
#include "mpbench/experiment/paper_comparison.hpp"
#include "mpbench/experiment/runner.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace {

using json = nlohmann::json;

std::atomic<bool> g_stop{false};
extern "C" void on_reproduce_interrupt(int) {
  if (g_stop.exchange(true)) std::_Exit(130);
}

struct ReproduceOptions {
  std::string scale = "quick";
  int maps_per_kind = 0;  // 0: the scale's (paper 600, quick 8)
  std::string real_source;
  json real = json::object();  // extra keys of the real set (size, yaw, min_density, ...)
  uint64_t seed = 2024;
};

// The paper's front-ends in its row order; A* (our JPS reference) and external planners are
// not part of its evaluation.
const std::vector<std::string> kPaperFrontends = {"jps", "rrtstar", "mpl", "sst", "dispersion"};

json reproduce_spec(const ReproduceOptions& o) {
  const int n = o.maps_per_kind > 0 ? o.maps_per_kind : o.scale == "paper" ? 600 : 8;
  // Maze difficulty varies through the wall deletion probability; obstacle maps draw their
  // fraction and shape shares from the generator's own ranges (docs/maps.md).
  json maps = json::array();
  if (!o.real_source.empty()) {
    json real = o.real;
    real["kind"] = "real";
    real["count"] = n;
    real["source"] = o.real_source;
    if (!real.contains("size")) real["size"] = {20, 10, 5};
    maps.push_back(real);
  }
  maps.push_back({{"kind", "maze"}, {"count", n}, {"params", {{"p", {0.0, 1.0}}}}});
  maps.push_back({{"kind", "obstacle"}, {"count", n}});
  return {{"name", "reproduce-" + o.scale},
          {"seed", o.seed},
          {"maps", maps},
          {"problems_per_map", 1},
          {"frontends", kPaperFrontends},
          {"backends", {"gcopter", "altro"}},
          {"budget_ms", 200}};
}

// On a terminal a bar; otherwise (a log, a cluster job) one line per 5 % so the wall time and
// the ETA are visible in any log.
struct Progress {
  bool tty = false;
  int last_step = -1;
  void operator()(const mpb::RunProgress& p) {
    const double rate = p.elapsed_s > 0 ? p.done_trials / p.elapsed_s : 0;
    const double eta = rate > 0 ? (p.total_trials - p.done_trials) / rate : 0;
    const double share = p.total_trials ? double(p.done_trials) / p.total_trials : 1;
    const int step = static_cast<int>(share * 20);
    if (!tty && step == last_step) return;
    last_step = step;
    std::fprintf(stderr,
                 "%sreproduce: %zu/%zu trials (%.0f%%), %.1f trials/s, elapsed %.0f s, "
                 "ETA %.0f s%s",
                 tty ? "\r" : "", p.done_trials, p.total_trials, 100 * share, rate, p.elapsed_s,
                 eta, tty ? "  " : "\n");
    std::fflush(stderr);
  }
};

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one;
}

}  // namespace

MPB_COMMAND(reproduce,
            "run the paper's evaluation and write Tables I and II beside the paper's "
            "(--scale quick|paper, --real SCAN, --out-dir DIR)") {
  ReproduceOptions o;
  o.scale = args.option_or("scale", "quick");
  if (o.scale != "quick" && o.scale != "paper")
    throw mpb::cli::UsageError("--scale must be quick or paper, got '" + o.scale + "'");
  o.maps_per_kind = static_cast<int>(args.integer("maps", 0));
  if (o.maps_per_kind < 0 || o.maps_per_kind > 10000)
    throw mpb::cli::UsageError("--maps must be in 1..10000 (maps per kind)");
  o.real_source = args.option_or("real", "");
  if (auto d = args.number("real-min-density")) o.real["min_density"] = *d;
  if (auto size = args.numbers("real-size", 3); !size.empty()) o.real["size"] = size;
  if (args.flag("real-yaw")) o.real["yaw"] = true;
  o.seed = args.seed("seed", 2024);
  const int threads = static_cast<int>(args.integer("threads", 0));
  const std::string dir = args.option_or("out-dir", "reproduce-" + o.scale);
  const bool print_spec = args.flag("print-spec");
  const bool quiet = args.flag("quiet");
  args.finish();
  if (threads < 0) throw mpb::cli::UsageError("--threads must be >= 0");

  const json spec_json = reproduce_spec(o);
  if (print_spec) {
    std::cout << spec_json.dump(2) << "\n";
    return 0;
  }
  auto spec = mpb::parse_experiment_spec(spec_json);
  if (!spec) {
    std::cerr << "mpbench reproduce: " << spec.error().message << "\n";
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "mpbench reproduce: cannot create '" << dir << "': " << ec.message() << "\n";
    return 1;
  }
  std::ofstream results(dir + "/results.jsonl", std::ios::trunc);
  if (!results) {
    std::cerr << "mpbench reproduce: cannot write '" << dir << "/results.jsonl'\n";
    return 1;
  }
  if (!quiet)
    std::cerr << "reproduce: " << o.scale << " scale, " << spec->map_count() << " maps, "
              << spec->trial_count() << " trials -> " << dir << "\n";

  mpb::RunOptions run;
  run.threads = threads;
  run.stop = &g_stop;
  Progress progress{!quiet && isatty(STDERR_FILENO) != 0};
  if (!quiet) run.on_progress = [&](const mpb::RunProgress& p) { progress(p); };
  g_stop = false;
  auto previous = std::signal(SIGINT, on_reproduce_interrupt);
  std::vector<mpb::TrialRecord> records;
  const mpb::Stopwatch clock;
  const size_t done = mpb::run_experiment(*spec, run, [&](const mpb::TrialResult& r) {
    results << mpb::to_json(r.record).dump() << '\n';
    records.push_back(r.record);
  });
  const double wall_s = clock.elapsed_ms() / 1000;
  std::signal(SIGINT, previous);
  if (progress.tty) std::cerr << "\n";
  results.close();
  if (done < static_cast<size_t>(spec->trial_count())) {
    std::cerr << "reproduce: stopped after " << done << " of " << spec->trial_count()
              << " trials; no report written\n";
    return 130;
  }

  const json summary = mpb::db::summarize_records(records);  // the server's SQL summary
  const mpb::PaperComparison comparison = mpb::compare_with_paper(summary);
  const int used_threads =
      threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  const json report{{"command", "mpbench reproduce --scale " + o.scale +
                                    (o.real_source.empty() ? "" : " --real " + o.real_source)},
                    {"scale", o.scale},
                    {"spec", spec->to_json()},
                    {"trials", done},
                    {"wall_time_s", wall_s},
                    {"threads", used_threads},
                    {"load_average_at_end", load_average()},
                    {"comparison", mpb::to_json(comparison)},
                    {"summary", summary}};
  char wall[64];
  std::snprintf(wall, sizeof wall, "%.0f s (%.1f min)", wall_s, wall_s / 60);
  std::string md =
      "# mpbench reproduce: " + o.scale + " scale\n\n" + "`" +
      report["command"].get<std::string>() + "`: " + std::to_string(spec->map_count()) + " maps (" +
      (o.real_source.empty() ? "" : "real crops of " + o.real_source + ", ") + "maze, obstacle), " +
      std::to_string(done) + " trials, seed " + std::to_string(o.seed) + ", " +
      std::to_string(used_threads) + " threads; wall time " + wall + ", load average " +
      load_average() + " at the end.\n\n" + mpb::to_markdown(comparison);
  auto written = mpb::write_file_atomic(dir + "/report.json", report.dump(2) + "\n");
  if (written) written = mpb::write_file_atomic(dir + "/report.md", md);
  if (!written) {
    std::cerr << "mpbench reproduce: " << written.error().message << "\n";
    return 1;
  }
  if (!quiet)
    std::cerr << "reproduce: " << done << " trials in " << wall
              << "; Table I cells: " << comparison.below << " below the paper, "
              << comparison.consistent << " consistent, " << comparison.above << " above -> " << dir
              << "/report.md\n";
  std::cout << md;
  return 0;
}

// mpbench fixture: fills a database with synthetic maps and trials (benchmarks, dashboard
// development). Not planning: values are drawn from a seeded RNG with plausible ranges, so the
// same arguments give the same database.
#include <cmath>
#include <iostream>
#include <random>

#include "cli/command.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace {

using nlohmann::json;

// A small 20 x 10 x 5 m grid at 0.5 m with a few random blocks, so the 3-D viewer has voxels.
mpb::VoxelMap fixture_voxels(std::mt19937_64& rng, const std::string& kind) {
  mpb::VoxelMap g(Eigen::Vector3d::Zero(), 0.5, Eigen::Vector3i(40, 20, 10));
  std::uniform_int_distribution<int> x(0, 39), y(0, 19), blocks(5, 25);
  const int n = blocks(rng);
  for (int b = 0; b < n; ++b) {
    const int cx = x(rng), cy = y(rng);
    const int h = kind == "maze" ? 10 : 1 + static_cast<int>(rng() % 10);
    for (int dx = 0; dx < 2; ++dx)
      for (int dy = 0; dy < 2; ++dy)
        for (int z = 0; z < h; ++z) {
          Eigen::Vector3i i(std::min(cx + dx, 39), std::min(cy + dy, 19), z);
          g.set_occupied(i);
        }
  }
  g.record.kind = kind;
  return g;
}

}  // namespace

MPB_COMMAND(fixture,
            "synthetic database for benchmarks and the dashboard: --db FILE [--maps 2000] "
            "[--trials 20000] [--seed 1] [--name fixture]") {
  const std::string db_path = args.required("db");
  const long long maps = args.integer("maps", 2000);
  const long long trials = args.integer("trials", 20000);
  const long long seed = args.integer("seed", 1);
  const std::string name = args.option_or("name", "fixture");
  args.finish();
  if (maps < 1 || maps > 1000000) throw mpb::cli::UsageError("--maps must be in [1, 1e6]");
  if (trials < 0 || trials > 10000000) throw mpb::cli::UsageError("--trials must be in [0, 1e7]");

  const std::vector<std::string> frontends = {"jps", "rrtstar", "mpl", "sst", "dispersion"};
  const std::vector<std::string> backends = {"gcopter", "altro"};
  const size_t pairs = frontends.size() * backends.size();
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);

  mpb::db::Database db(db_path);
  db.write([&](mpb::db::Connection& c) {
    // One big transaction: a larger page cache keeps SQLite from spilling it to the WAL early.
    c.exec("PRAGMA cache_size=-131072");
    mpb::db::ExperimentRow e;
    e.name = name;
    e.spec = {{"name", name},
              {"seed", seed},
              {"fixture", true},
              {"frontends", frontends},
              {"backends", backends},
              {"maps",
               {{{"kind", "maze"}, {"count", (maps + 1) / 2}},
                {{"kind", "obstacle"}, {"count", maps / 2}}}}};
    e.status = "done";
    e.started = e.finished = mpb::db::now_iso();
    e.total_trials = trials;
    mpb::db::insert_experiment(c, e);

    std::vector<int64_t> map_ids;
    std::vector<std::string> uids, kinds;
    std::vector<json> ecs_of;
    for (long long m = 0; m < maps; ++m) {
      mpb::db::MapRow row;
      row.kind = m % 2 == 0 ? "maze" : "obstacle";
      row.uid = row.kind + "-fixture-" + std::to_string(seed) + "-" + std::to_string(m);
      row.seed = m;
      row.params = row.kind == "maze" ? json{{"p", u(rng)}} : json{{"cylinders", 10}};
      const auto grid = fixture_voxels(rng, row.kind);
      row.origin = {0, 0, 0};
      row.size = {20, 10, 5};
      row.resolution = 0.5;
      row.dims = {40, 20, 10};
      row.encoding = "mpmap";
      row.data = mpb::encode_mpmap(grid);
      const double density = 0.02 + 0.3 * u(rng);
      row.ecs = mpb::db::EcsRow{density,
                                0.05 + 0.5 * u(rng),
                                0.2 + 0.7 * u(rng),
                                0.2,
                                6250,
                                static_cast<int64_t>(density * 6250)};
      map_ids.push_back(mpb::db::upsert_map(c, row));
      uids.push_back(row.uid);
      kinds.push_back(row.kind);
      ecs_of.push_back({{"density", row.ecs->density},
                        {"clutter", row.ecs->clutter},
                        {"structure", row.ecs->structure}});
    }
    for (long long t = 0; t < trials; ++t) {
      // Trials walk maps x problems x pairs; with 2,000 maps and 20,000 trials each map has one
      // problem flown by all ten pairs.
      const size_t pair = static_cast<size_t>(t) % pairs;
      const long long task = t / static_cast<long long>(pairs);
      const size_t m = static_cast<size_t>(task % maps);
      const long long problem = task / maps;
      const std::string& fe = frontends[pair / backends.size()];
      const std::string& be = backends[pair % backends.size()];
      const bool fe_ok = u(rng) < 0.9;
      const bool ok = fe_ok && u(rng) < 0.8;
      json line = {{"experiment", name},
                   {"task_index", task},
                   {"backend_index", pair % backends.size()},
                   {"map_index", m},
                   {"map_uid", uids[m]},
                   {"map_kind", kinds[m]},
                   {"map_seed", m},
                   {"ecs", ecs_of[m]},
                   {"problem_index", problem},
                   {"start", {1.0, 1.0, 1.5}},
                   {"goal", {19.0, 9.0, 1.5}},
                   {"frontend", fe},
                   {"backend", be},
                   {"seed", 1000 + task},
                   {"frontend_success", fe_ok},
                   {"frontend_reason", fe_ok ? "" : "timeout"},
                   {"frontend_ms", 1 + 50 * u(rng)},
                   {"frontend_length_m", 20 + 10 * u(rng)},
                   {"frontend_expansions", static_cast<int64_t>(1000 * u(rng))},
                   {"corridor_ms", fe_ok ? json(2 * u(rng)) : json(nullptr)},
                   {"polytopes", fe_ok ? json(5 + static_cast<int>(10 * u(rng))) : json(nullptr)},
                   {"backend_success", ok},
                   {"backend_ms", fe_ok ? json(10 + 100 * u(rng)) : json(nullptr)},
                   {"success", ok},
                   {"collision", false},
                   {"failure_stage", ok ? "" : (fe_ok ? "backend" : "frontend")},
                   {"failure_reason", ok ? "" : (fe_ok ? "infeasible" : "timeout")},
                   {"duration_s", ok ? json(8 + 4 * u(rng)) : json(nullptr)},
                   {"jerk_integral", ok ? json(1 + 5 * u(rng)) : json(nullptr)},
                   {"tracking_error_m", ok ? json(0.01 + 0.05 * u(rng)) : json(nullptr)},
                   {"rpm3_mean", ok ? json(2e10 + 1e10 * u(rng)) : json(nullptr)},
                   {"max_speed", ok ? json(2 + u(rng)) : json(nullptr)},
                   {"max_thrust", ok ? json(15 + 10 * u(rng)) : json(nullptr)}};
      auto id = mpb::db::insert_trial(c, e.id, std::nullopt, map_ids[m], line);
      if (id && ok) {
        json path = {{1.0, 1.0, 1.5}, {10.0, 5.0, 1.5}, {19.0, 9.0, 1.5}};
        json traj = json::array(), flown = json::array();
        for (int k = 0; k <= 20; ++k) {
          const double s = k / 20.0;
          traj.push_back({s * 10, 1 + 18 * s, 1 + 8 * s, 1.5, 1.8, 0.8, 0.0, 14.7});
          flown.push_back({s * 10, 1 + 18 * s, 1 + 8 * s + 0.01, 1.5});
        }
        mpb::db::put_trajectory(c, *id,
                                {{"frontend_path", path},
                                 {"polytopes", json::array()},
                                 {"trajectory", traj},
                                 {"flown", flown}});
      }
    }
  });
  std::cout << "fixture: " << maps << " maps and " << trials << " trials in " << db_path << "\n";
  return 0;
}

// mpbench fixture: fills a database (or a result file) with synthetic maps and trials
// (benchmarks, dashboard development). Not planning: every field of the trial record gets a value
// drawn from a seeded RNG by its type and unit, so the same arguments give the same database.
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "cli/command.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/db/compress.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/trial_record.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/voxel_map.hpp"
#include "mpbench/sim/sim_settings.hpp"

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

json resolved(const mpb::Result<mpb::ParamSpecs>& specs, const std::string& name) {
  if (!specs) return nullptr;
  auto values = mpb::resolve_params(*specs, nullptr, name);
  return values ? values->to_json() : json(nullptr);
}

// A plausible value for every field of the record, by its type and unit, so the fixture fills
// every column, including fields added to the table after this was written.
void fill_every_field(mpb::TrialRecord& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& f : mpb::trial_fields())
    std::visit(
        [&](auto member) {
          auto& v = r.*member;
          using T = std::remove_reference_t<decltype(v)>;
          if constexpr (std::is_same_v<T, mpb::OptReal>) {
            const double scale = f.unit == "ms" ? 100 : f.unit == "(rad/s)^3" ? 3e10 : 10;
            v = scale * (0.05 + u(rng));
          } else if constexpr (std::is_same_v<T, mpb::OptInt>) {
            v = static_cast<int64_t>(1000 * u(rng));
          } else if constexpr (std::is_same_v<T, mpb::OptBool>) {
            v = false;
          } else if constexpr (std::is_same_v<T, mpb::OptText>) {
            v = "";
          }
        },
        f.member);
}

// The pipeline's invariants: a failed stage ends the trial, later stages did not run.
void apply_outcome(mpb::TrialRecord& r, bool frontend_ok, bool backend_ok) {
  r.budget_ms = 200.0;  // the paper's
  r.budget_iters.reset();
  r.frontend_success = frontend_ok;
  r.frontend_reason = frontend_ok ? "" : "timeout";
  const bool ok = frontend_ok && backend_ok;
  r.backend_success = frontend_ok ? std::optional<bool>(backend_ok) : std::nullopt;
  r.backend_reason =
      frontend_ok ? std::optional<std::string>(backend_ok ? "" : "infeasible") : std::nullopt;
  r.success = ok;
  r.collision = false;
  r.sim_diverged = ok ? std::optional<bool>(false) : std::nullopt;
  r.failure_stage = ok ? "" : (frontend_ok ? "backend" : "frontend");
  r.failure_reason = ok ? "" : (frontend_ok ? "infeasible" : "timeout");
  if (!frontend_ok) {
    r.corridor_ms.reset();
    r.polytopes.reset();
    r.backend_ms.reset();
    r.backend_roundtrip_ms.reset();
    r.backend_iterations.reset();
    r.backend_cost.reset();
    r.backend_violation.reset();
  }
  if (!ok) {
    for (const auto& f : mpb::trial_fields())
      if (f.role == mpb::FieldRole::mean)
        if (auto m = std::get_if<mpb::OptReal mpb::TrialRecord::*>(&f.member)) (r.*(*m)).reset();
    r.max_speed.reset();
    r.max_thrust.reset();
    r.min_clearance_m.reset();
  }
}

// The viewer's artifacts of a successful fixture trial (the same for every one).
json fixture_artifacts() {
  json path = {{1.0, 1.0, 1.5}, {10.0, 5.0, 1.5}, {19.0, 9.0, 1.5}};
  json traj = json::array(), flown = json::array();
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0;
    traj.push_back({s * 10, 1 + 18 * s, 1 + 8 * s, 1.5, 1.8, 0.8, 0.0, 14.7});
    flown.push_back({s * 10, 1 + 18 * s, 1 + 8 * s + 0.01, 1.5});
  }
  return {{"frontend_path", path},
          {"polytopes", json::array()},
          {"trajectory", traj},
          {"flown", flown}};
}

// The fixture's maps and trials, the same whatever the output: the records walk maps x problems x
// pairs (with 2,000 maps and 20,000 trials each map has one problem flown by all ten pairs).
class Fixture {
 public:
  Fixture(long long maps, long long seed, std::string name) : rng_(static_cast<uint64_t>(seed)) {
    for (long long m = 0; m < maps; ++m) {
      mpb::db::MapRow row;
      row.kind = m % 2 == 0 ? "maze" : "obstacle";
      row.uid = row.kind + "-fixture-" + std::to_string(seed) + "-" + std::to_string(m);
      row.seed = m;
      row.params = row.kind == "maze" ? json{{"p", u_(rng_)}} : json{{"cylinders", 10}};
      row.origin = {0, 0, 0};
      row.size = {20, 10, 5};
      row.resolution = 0.5;
      row.dims = {40, 20, 10};
      row.encoding = "mpmap";
      const double density = 0.02 + 0.3 * u_(rng_);
      row.ecs = mpb::db::EcsRow{density,
                                0.05 + 0.5 * u_(rng_),
                                0.2 + 0.7 * u_(rng_),
                                0.2,
                                6250,
                                static_cast<int64_t>(density * 6250)};
      maps_.push_back(std::move(row));
    }
    for (size_t pair = 0; pair < frontends_.size() * backends_.size(); ++pair) {
      mpb::TrialRecord r;  // per pair: identity and resolved parameters
      r.experiment = name;
      r.frontend = frontends_[pair / backends_.size()];
      r.backend = backends_[pair % backends_.size()];
      r.backend_index = static_cast<int64_t>(pair % backends_.size());
      r.frontend_params = resolved(mpb::frontend_params(r.frontend), r.frontend);
      r.backend_params = resolved(mpb::backend_params(r.backend), r.backend);
      r.robot = mpb::to_json(mpb::RobotLimits{});
      // The simulator's default settings, as a real line records them.
      r.sim_params = mpb::sim_options_to_json(mpb::SimOptions{});
      r.sim_params["fixture"] = true;
      templates_.push_back(std::move(r));
    }
  }

  std::vector<mpb::db::MapRow>& maps() { return maps_; }
  // A voxel grid for map m (drawn when the map is stored).
  mpb::VoxelMap voxels(size_t m) { return fixture_voxels(rng_, maps_[m].kind); }
  json spec(const std::string& name, long long seed) const {
    const auto n = static_cast<long long>(maps_.size());
    return {
        {"name", name},
        {"seed", seed},
        {"fixture", true},
        {"frontends", frontends_},
        {"backends", backends_},
        {"maps",
         {{{"kind", "maze"}, {"count", (n + 1) / 2}}, {{"kind", "obstacle"}, {"count", n / 2}}}}};
  }

  // Trial t: every field of the record drawn by its type, then the pipeline's shape.
  mpb::TrialRecord record(long long t, bool with_grid) {
    const size_t pair = static_cast<size_t>(t) % templates_.size();
    const long long task = t / static_cast<long long>(templates_.size());
    const long long n = static_cast<long long>(maps_.size());
    const size_t m = static_cast<size_t>(task % n);
    const mpb::db::MapRow& map = maps_[m];
    mpb::TrialRecord r = templates_[pair];
    fill_every_field(r, rng_);
    r.task_index = task;
    r.map_index = static_cast<int64_t>(m);
    r.map_uid = map.uid;
    r.map_kind = map.kind;
    r.map_params = map.params;
    r.map_seed = map.seed;
    r.ecs = mpb::EcsValue{map.ecs->density, map.ecs->clutter, map.ecs->structure};
    r.map_origin = map.origin;
    r.map_size = map.size;
    // Result lines without a grid: the fixture's maps are not a generator's, so an import must
    // not try to regenerate them.
    if (with_grid)
      r.resolution = map.resolution;
    else
      r.resolution.reset();
    r.problem_index = task / n;
    r.start = std::array<double, 3>{1.0, 1.0, 1.5};
    r.goal = std::array<double, 3>{19.0, 9.0, 1.5};
    r.seed = 1000 + task;
    const bool frontend_ok = u_(rng_) < 0.9;
    apply_outcome(r, frontend_ok, u_(rng_) < 0.8);
    return r;
  }

 private:
  const std::vector<std::string> frontends_ = {"jps", "rrtstar", "mpl", "sst", "dispersion"};
  const std::vector<std::string> backends_ = {"gcopter", "altro"};
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  std::vector<mpb::db::MapRow> maps_;
  std::vector<mpb::TrialRecord> templates_;
};

int write_database(Fixture& fixture, const std::string& path, const std::string& name,
                   long long seed, long long trials) {
  // The artifacts are the same for every successful trial: compressed once.
  const std::string raw = fixture_artifacts().dump();
  const std::string compressed = mpb::db::deflate_bytes(raw);
  mpb::db::Database db(path);
  db.write([&](mpb::db::Connection& c) {
    // One big transaction: a larger page cache keeps SQLite from spilling it to the WAL early.
    c.exec("PRAGMA cache_size=-131072");
    mpb::db::ExperimentRow e;
    e.name = name;
    e.spec = fixture.spec(name, seed);
    e.status = "done";
    e.started = e.finished = mpb::db::now_iso();
    e.total_trials = trials;
    mpb::db::insert_experiment(c, e);
    std::vector<int64_t> map_ids;
    for (size_t m = 0; m < fixture.maps().size(); ++m) {
      auto& row = fixture.maps()[m];
      row.data = mpb::encode_mpmap(fixture.voxels(m));
      map_ids.push_back(mpb::db::upsert_map(c, row));
      row.data.clear();
    }
    mpb::db::TrialInserter inserter(c);
    mpb::db::Statement artifacts(
        c, "INSERT OR REPLACE INTO trajectories (trial_id, raw_size, data) VALUES (?,?,?)");
    for (long long t = 0; t < trials; ++t) {
      const mpb::TrialRecord r = fixture.record(t, true);
      auto id = inserter.insert(e.id, std::nullopt, map_ids[static_cast<size_t>(r.map_index)], r);
      if (!id || !r.success) continue;
      artifacts.reset();
      artifacts.bind(1, *id).bind(2, static_cast<int64_t>(raw.size())).bind_blob(3, compressed);
      artifacts.run();
    }
  });
  return 0;
}

// The same trials as result lines, for benchmarks of `mpbench import`.
int write_lines(Fixture& fixture, const std::string& path, long long trials) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) {
    std::cerr << "mpbench fixture: cannot write '" << path << "'\n";
    return 1;
  }
  for (long long t = 0; t < trials; ++t)
    out << mpb::to_json(fixture.record(t, false)).dump() << '\n';
  return out ? 0 : 1;
}

}  // namespace

MPB_COMMAND(fixture,
            "synthetic results for benchmarks and the dashboard: --db FILE (a database) or "
            "--jsonl FILE (result lines) [--maps 2000] [--trials 20000] [--seed 1] "
            "[--name fixture]") {
  const auto db_path = args.option("db");
  const auto jsonl_path = args.option("jsonl");
  const long long maps = args.integer("maps", 2000);
  const long long trials = args.integer("trials", 20000);
  const long long seed = args.integer("seed", 1);
  const std::string name = args.option_or("name", "fixture");
  args.finish();
  if (!db_path == !jsonl_path) throw mpb::cli::UsageError("give one of --db FILE or --jsonl FILE");
  if (maps < 1 || maps > 1000000) throw mpb::cli::UsageError("--maps must be in [1, 1e6]");
  if (trials < 0 || trials > 10000000) throw mpb::cli::UsageError("--trials must be in [0, 1e7]");
  Fixture fixture(maps, seed, name);
  const int code = db_path ? write_database(fixture, *db_path, name, seed, trials)
                           : write_lines(fixture, *jsonl_path, trials);
  if (code == 0)
    std::cout << "fixture: " << maps << " maps and " << trials << " trials in "
              << (db_path ? *db_path : *jsonl_path) << "\n";
  return code;
}

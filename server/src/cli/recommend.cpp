// mpbench recommend --db lab.db (--map-id N | --map FILE.mpmap | --ecs d,c,s) [--k 20]
//                   [--experiment ID] [--radius R] [--json]
// "Which planner pair should I fly here?": pairs ranked on the k maps of the results database
// nearest in ECS space (docs/experiments.md, "Recommendations").
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/recommend.hpp"
#include "mpbench/experiment/recommend.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace {

std::string percent(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100 * v);
  return buf;
}

std::string number(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

void print_table(const mpb::Recommendation& r) {
  std::printf("target ECS: density %.4f, clutter %.4f, structure %.4f\n", r.target.x(),
              r.target.y(), r.target.z());
  if (r.neighbours.empty()) {
    std::printf("no maps with results in the database yet\n");
    return;
  }
  std::printf("pooled over the %zu nearest maps with results (scaled ECS distance <= %.3f)\n\n",
              r.neighbours.size(), r.radius);
  std::printf("%-4s %-12s %-9s %-16s %7s %5s %11s %8s %10s %5s\n", "rank", "front-end", "back-end",
              "success (lower)", "trials", "maps", "compute ms", "traj s", "jerk", "coll");
  int rank = 0;
  for (const auto& p : r.pairs) {
    const std::string success = percent(p.success_rate) + " (" + percent(p.success_lower) + ")";
    std::printf("%-4d %-12s %-9s %-16s %7lld %5lld %11s %8s %10s %5lld\n", ++rank,
                p.frontend.c_str(), p.backend.c_str(), success.c_str(),
                static_cast<long long>(p.trials), static_cast<long long>(p.maps),
                number(p.mean_compute_ms, "%.1f").c_str(),
                number(p.mean_duration_s, "%.2f").c_str(), number(p.mean_jerk, "%.1f").c_str(),
                static_cast<long long>(p.collisions));
  }
}

}  // namespace

MPB_COMMAND(recommend,
            "rank planner pairs for a map from the results database (--db, --map-id | --map | "
            "--ecs, --k)") {
  const std::string db_path = args.required("db");
  const auto map_id = args.option("map-id");
  const auto map_file = args.option("map");
  const auto ecs_values = args.option("ecs");
  const long long k = args.integer("k", 20);
  const long long experiment = args.integer("experiment", 0);
  const double radius = args.number("radius", 0.2);
  const bool as_json = args.flag("json");
  args.finish();
  if ((map_id ? 1 : 0) + (map_file ? 1 : 0) + (ecs_values ? 1 : 0) != 1)
    throw mpb::cli::UsageError("give exactly one of --map-id N, --map FILE.mpmap, --ecs d,c,s");
  if (k < 1 || k > 1000) throw mpb::cli::UsageError("--k must be in [1, 1000]");
  if (experiment < 0) throw mpb::cli::UsageError("--experiment must be a positive id");
  if (!(radius > 0)) throw mpb::cli::UsageError("--radius must be positive");
  // Never create a database: a mistyped path must be an error, not an empty answer.
  if (!std::filesystem::is_regular_file(db_path)) {
    std::cerr << "mpbench recommend: no database at '" << db_path << "'\n";
    return 1;
  }
  mpb::db::Database database(db_path);

  Eigen::Vector3d target;
  if (ecs_values) {
    const auto v = mpb::cli::parse_numbers(*ecs_values, "--ecs");
    if (v.size() != 3) throw mpb::cli::UsageError("--ecs takes density,clutter,structure");
    target = {v[0], v[1], v[2]};
  } else if (map_file) {
    auto map = mpb::load_mpmap(*map_file);
    auto ecs = map ? mpb::ecs_of_map(*map, radius) : mpb::Result<mpb::Ecs>(map.error());
    if (!ecs) {
      std::cerr << "mpbench recommend: " << *map_file << ": " << ecs.error().message << "\n";
      return 1;
    }
    target = {ecs->density, ecs->clutter, ecs->structure};
  } else {
    const long long id = std::atoll(map_id->c_str());
    auto row = id > 0
                   ? database.read([&](mpb::db::Connection& c) { return mpb::db::get_map(c, id); })
                   : std::nullopt;
    if (!row) {
      std::cerr << "mpbench recommend: no map " << *map_id << " in " << db_path << "\n";
      return 1;
    }
    if (!row->ecs) {
      std::cerr << "mpbench recommend: map " << id << " has no ECS\n";
      return 1;
    }
    target = {row->ecs->density, row->ecs->clutter, row->ecs->structure};
  }
  const auto outcomes = database.read(
      [&](mpb::db::Connection& c) { return mpb::db::map_pair_outcomes(c, experiment); });
  const mpb::Recommendation r = mpb::recommend_pairs(target, outcomes, static_cast<int>(k));
  if (as_json)
    std::cout << mpb::to_json(r, static_cast<int>(k)).dump(2) << "\n";
  else
    print_table(r);
  return 0;
}

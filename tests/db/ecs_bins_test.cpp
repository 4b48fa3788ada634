// The ECS scatter's points (pairs per map from the trials, pages by map id) on a real SQLite file,
// and the binning of db/ecs_bins.hpp against hand-placed maps: counts per cell, bin edges, the
// closed last bin, equal values, maps without a finite value, the order of the cells.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/ecs_bins.hpp"
#include "mpbench/db/ecs_scatter.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using nlohmann::json;
using testing_support::TempDir;

EcsPoint point(int64_t id, const std::string& kind, double density, double clutter,
               double structure = 0.5, int64_t total = 2, int64_t succeeded = 1) {
  return {id, kind, density, clutter, structure, total, succeeded};
}

const EcsGrid kFourByTwo{{EcsComponent::density, EcsComponent::clutter}, {4, 2}};

TEST(EcsBins, ValuesOnTheEdgesGoToTheUpperBinAndTheMaximumToTheLast) {
  // density spans [0, 1] in four bins of 0.25 (exact in binary); clutter [0, 1] in two.
  const std::vector<EcsPoint> maps = {
      point(10, "maze", 0.0, 0.0),  point(11, "maze", 0.25, 0.0), point(12, "maze", 0.5, 0.49),
      point(13, "maze", 0.74, 0.5), point(14, "maze", 0.75, 1.0), point(15, "maze", 1.0, 1.0),
  };
  const json b = bin_ecs_points(maps, kFourByTwo);
  EXPECT_EQ(b["binned"], true);
  EXPECT_EQ(b["maps_total"], 6);
  EXPECT_EQ(b["unplaced"], 0);
  EXPECT_EQ(b["grid"]["axes"], json({"density", "clutter"}));
  EXPECT_EQ(b["grid"]["bins"], json({4, 2}));
  EXPECT_EQ(b["grid"]["ranges"], json({{0.0, 1.0}, {0.0, 1.0}}));
  std::vector<std::pair<json, int64_t>> got;
  for (const auto& c : b["cells"]) got.emplace_back(c["index"], c["count"].get<int64_t>());
  const std::vector<std::pair<json, int64_t>> want = {
      {json({0, 0}), 1},  // 0
      {json({1, 0}), 1},  // 0.25: the edge belongs to the bin above
      {json({2, 0}), 1},  // 0.5, clutter 0.49
      {json({2, 1}), 1},  // 0.74, clutter 0.5 (the edge)
      {json({3, 1}), 2},  // 0.75 and the maximum 1.0 (the last bin is closed)
  };
  EXPECT_EQ(got, want);
  const json& last = b["cells"].back();
  EXPECT_EQ(last["id"], 14);  // the smallest id of the cell
  EXPECT_DOUBLE_EQ(last["density"].get<double>(), 0.875);
  EXPECT_DOUBLE_EQ(last["clutter"].get<double>(), 1.0);
}

TEST(EcsBins, KindsShareOneGridAndCellsComeByKindThenIndex) {
  const std::vector<EcsPoint> maps = {
      point(7, "obstacle", 0.9, 0.1, 0.2, 10, 4),
      point(3, "maze", 0.1, 0.9, 0.6, 10, 10),
      point(5, "maze", 0.2, 0.8, 0.8, 10, 6),
      point(4, "obstacle", 0.1, 0.9, 0.4, 10, 2),
      point(9, "maze", NAN, 0.5),  // no place on the axes
  };
  const json b = bin_ecs_points(maps, kFourByTwo);
  EXPECT_EQ(b["maps_total"], 5);
  EXPECT_EQ(b["unplaced"], 1);
  EXPECT_EQ(b["kinds"], json({{"maze", 2}, {"obstacle", 2}}));
  // density [0.1, 0.9]: w = 0.2; clutter [0.1, 0.9]: w = 0.4.
  EXPECT_EQ(b["grid"]["ranges"][0][0], 0.1);
  EXPECT_EQ(b["grid"]["ranges"][0][1], 0.9);
  ASSERT_EQ(b["cells"].size(), 3u);
  const json& maze = b["cells"][0];
  EXPECT_EQ(maze["kind"], "maze");
  EXPECT_EQ(maze["index"], json({0, 1}));
  EXPECT_EQ(maze["count"], 2);
  EXPECT_EQ(maze["id"], 3);
  EXPECT_NEAR(maze["structure"].get<double>(), 0.7, 1e-12);
  EXPECT_NEAR(maze["pairs_succeeded"].get<double>(), 8, 1e-12);
  EXPECT_NEAR(maze["pairs_total"].get<double>(), 10, 1e-12);
  EXPECT_EQ(b["cells"][1]["kind"], "obstacle");
  EXPECT_EQ(b["cells"][1]["index"], json({0, 1}));  // lines up with the maze cell
  EXPECT_EQ(b["cells"][2]["index"], json({3, 0}));
}

TEST(EcsBins, EqualValuesAndThreeAxes) {
  const std::vector<EcsPoint> maps = {point(1, "real", 0.3, 0.2, 0.1),
                                      point(2, "real", 0.3, 0.4, 0.9)};
  const EcsGrid grid = default_ecs_grid(3);
  ASSERT_EQ(grid.bins, (std::vector<int>{12, 8, 8}));
  const json b = bin_ecs_points(maps, grid);
  // All densities equal: the axis is widened to [v - 0.5, v + 0.5] and both fall in its middle.
  EXPECT_EQ(b["grid"]["ranges"][0], json({0.3 - 0.5, 0.3 + 0.5}));
  ASSERT_EQ(b["cells"].size(), 2u);
  EXPECT_EQ(b["cells"][0]["index"], json({6, 0, 0}));
  EXPECT_EQ(b["cells"][1]["index"], json({6, 7, 7}));
  EXPECT_EQ(bin_ecs_points({}, grid)["cells"], json::array());
  EXPECT_EQ(parse_ecs_component("clutter"), EcsComponent::clutter);
  EXPECT_FALSE(parse_ecs_component("height"));
}

// "u<i>" (appended: GCC 12 warns about `"u" + std::to_string(i)` with -Wrestrict).
std::string uid(size_t i) {
  std::string s = "u";
  s += std::to_string(i);
  return s;
}

// Two experiments over four maps, the last without an ECS. Pairs per map counted by hand.
struct EcsFixture {
  TempDir dir;
  Database db{dir.file("ecs.db")};
  int64_t one = 0, two = 0;
  std::vector<int64_t> maps;
  EcsFixture() {
    db.write([&](Connection& c) {
      for (const char* e : {"one", "two"}) {
        ExperimentRow row;
        row.name = e;
        (std::string(e) == "one" ? one : two) = insert_experiment(c, row);
      }
      for (size_t i = 0; i < 4; ++i) {
        MapRow m;
        m.uid = uid(i);
        m.kind = i % 2 ? "obstacle" : "maze";
        if (i < 3) m.ecs = EcsRow{0.1 * (i + 1), 0.2, 0.3, 0.2, 100, 10};
        maps.push_back(upsert_map(c, m));
      }
    });
  }
  void add(int64_t experiment, size_t map, int problem, const std::string& fe,
           const std::string& be, bool ok) {
    TrialRecord r;
    r.experiment = experiment == one ? "one" : "two";
    r.map_uid = uid(map);
    r.map_kind = "maze";
    r.problem_index = problem;
    r.frontend = fe;
    r.backend = be;
    r.seed = 1;
    r.success = ok;
    r.frontend_success = true;
    db.write([&](Connection& c) { insert_trial(c, experiment, std::nullopt, maps[map], r); });
  }
};

TEST(EcsPoints, PairsPerMapFromTheTrialsPerExperimentAndOverAll) {
  EcsFixture fx;
  // map 0: jps/gcopter fails then succeeds (ok), jps/altro fails (not ok), mpl/altro ok.
  fx.add(fx.one, 0, 0, "jps", "gcopter", false);
  fx.add(fx.one, 0, 1, "jps", "gcopter", true);
  fx.add(fx.one, 0, 0, "jps", "altro", false);
  fx.add(fx.one, 0, 0, "mpl", "altro", true);
  // map 1: only experiment two; map 3 (no ECS): experiment one.
  fx.add(fx.two, 1, 0, "jps", "altro", true);
  fx.add(fx.one, 3, 0, "jps", "altro", true);
  // map 0 in experiment two as well: a pair that failed there.
  fx.add(fx.two, 0, 0, "sst", "gcopter", false);
  const auto one = fx.db.read([&](Connection& c) { return ecs_points(c, fx.one); });
  ASSERT_EQ(one.maps.size(), 1u);  // map 1 is not experiment one's; map 3 has no ECS
  EXPECT_EQ(one.maps[0].id, fx.maps[0]);
  EXPECT_EQ(one.maps[0].pairs_total, 3);
  EXPECT_EQ(one.maps[0].pairs_succeeded, 2);
  EXPECT_FALSE(one.next_after);
  const auto all = fx.db.read([&](Connection& c) { return ecs_points(c, 0); });
  ASSERT_EQ(all.maps.size(), 3u);  // every map with an ECS, with trials or not
  EXPECT_EQ(all.maps[0].pairs_total, 4);
  EXPECT_EQ(all.maps[0].pairs_succeeded, 2);
  EXPECT_EQ(all.maps[1].pairs_total, 1);
  EXPECT_EQ(all.maps[1].kind, "obstacle");
  EXPECT_EQ(all.maps[2].pairs_total, 0);
  EXPECT_DOUBLE_EQ(all.maps[2].density, 0.3);
}

TEST(EcsPoints, PagesCoverEveryMapOnceAndCountOnlyTheirOwnTrials) {
  EcsFixture fx;
  for (size_t m : {0, 1, 2}) fx.add(fx.one, m, 0, "jps", "gcopter", m != 1);
  std::vector<int64_t> seen;
  int64_t after = 0;
  for (int page = 0; page < 10; ++page) {
    const auto p = fx.db.read([&](Connection& c) { return ecs_points(c, fx.one, after, 2); });
    for (const auto& m : p.maps) {
      seen.push_back(m.id);
      EXPECT_EQ(m.pairs_total, 1);
      EXPECT_EQ(m.pairs_succeeded, m.id == fx.maps[1] ? 0 : 1);
    }
    if (!p.next_after) break;
    after = *p.next_after;
  }
  EXPECT_EQ(seen, (std::vector<int64_t>{fx.maps[0], fx.maps[1], fx.maps[2]}));
  const auto exact = fx.db.read([&](Connection& c) { return ecs_points(c, fx.one, 0, 3); });
  EXPECT_EQ(exact.maps.size(), 3u);
  EXPECT_FALSE(exact.next_after);  // nothing beyond: no empty page to ask for
}

}  // namespace
}  // namespace mpb::db

// GET /api/recommend and `mpbench recommend` over a real database: the ranking of imported
// trials, the nearest maps, and clear errors for bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/import.hpp"
#include "mpbench/db/maps.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

json trial(const std::string& map, json ecs, const std::string& fe, int k, bool success) {
  json l = {{"experiment", "rec"},  {"map_uid", map},     {"map_kind", "maze"},
            {"map_index", 0},       {"problem_index", k}, {"frontend", fe},
            {"backend", "gcopter"}, {"seed", k},          {"success", success},
            {"frontend_ms", 4.0},   {"corridor_ms", 1.0}, {"backend_ms", 5.0},
            {"duration_s", 3.0}};
  if (!ecs.is_null()) l["ecs"] = ecs;
  return l;
}

// Two dense maps where jps wins, one sparse map where rrtstar wins, and a map with no ECS.
std::string make_database(TempDir& dir) {
  const std::string path = dir.file("rec.db");
  std::vector<json> lines;
  const json dense1 = {{"density", 0.20}, {"clutter", 0.4}, {"structure", 0.5}};
  const json dense2 = {{"density", 0.21}, {"clutter", 0.4}, {"structure", 0.5}};
  const json sparse = {{"density", 0.02}, {"clutter", 0.1}, {"structure", 0.9}};
  for (int k = 0; k < 10; ++k) {
    lines.push_back(trial("maze-dense1", dense1, "jps", k, true));
    lines.push_back(trial("maze-dense1", dense1, "rrtstar", k, k < 3));
    lines.push_back(trial("maze-dense2", dense2, "jps", k, k < 9));
    lines.push_back(trial("maze-dense2", dense2, "rrtstar", k, k < 4));
    lines.push_back(trial("maze-sparse", sparse, "jps", k, k < 2));
    lines.push_back(trial("maze-sparse", sparse, "rrtstar", k, true));
    lines.push_back(trial("maze-unknown", nullptr, "jps", k, true));
  }
  db::Database database(path);
  database.write([&](db::Connection& c) { db::import_lines(c, lines, "rec"); });
  return path;
}

int64_t map_id(const std::string& db, const std::string& uid) {
  db::Database database(db);
  return *database.read([&](db::Connection& c) { return db::find_map_id(c, uid); });
}

TEST(Recommend, ApiRanksPairsOnTheNearestMaps) {
  TempDir dir;
  const std::string db = make_database(dir);
  const int64_t dense1 = map_id(db, "maze-dense1"), sparse = map_id(db, "maze-sparse");
  const int64_t unknown = map_id(db, "maze-unknown");
  ServerProcess server(db);
  auto c = server.client();

  auto near_dense = testing_support::body_json(
      c.Get(("/api/recommend?k=2&map_id=" + std::to_string(dense1)).c_str()));
  ASSERT_EQ(near_dense["neighbours"].size(), 2u) << near_dense.dump();
  EXPECT_EQ(near_dense["neighbours"][0]["map_id"], dense1);
  EXPECT_EQ(near_dense["neighbours"][0]["distance"], 0.0);
  ASSERT_EQ(near_dense["pairs"].size(), 2u);
  EXPECT_EQ(near_dense["pairs"][0]["frontend"], "jps");  // 19 of 20 on the two dense maps
  EXPECT_EQ(near_dense["pairs"][0]["successes"], 19);
  EXPECT_EQ(near_dense["pairs"][0]["trials"], 20);
  EXPECT_EQ(near_dense["pairs"][0]["maps"], 2);
  EXPECT_NEAR(near_dense["pairs"][0]["mean_compute_ms"].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(near_dense["pairs"][1]["frontend"], "rrtstar");
  EXPECT_EQ(near_dense["pairs"][1]["successes"], 7);

  auto near_sparse = testing_support::body_json(
      c.Get(("/api/recommend?k=1&map_id=" + std::to_string(sparse)).c_str()));
  EXPECT_EQ(near_sparse["pairs"][0]["frontend"], "rrtstar");
  // The same target given as ECS values.
  auto by_values = testing_support::body_json(
      c.Get("/api/recommend?k=1&density=0.02&clutter=0.1&structure=0.9"));
  EXPECT_EQ(by_values["pairs"], near_sparse["pairs"]);
  EXPECT_EQ(by_values["target"]["structure"], 0.9);

  for (const std::string& bad :
       {std::string("/api/recommend"), std::string("/api/recommend?density=0.1&clutter=0.1"),
        std::string("/api/recommend?map_id=1&density=0.1&clutter=0.1&structure=0.1"),
        std::string("/api/recommend?density=x&clutter=0.1&structure=0.1"),
        std::string("/api/recommend?map_id=" + std::to_string(dense1) + "&k=0"),
        std::string("/api/recommend?map_id=" + std::to_string(dense1) + "&k=1001")}) {
    auto r = c.Get(bad.c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << bad << " " << r->body;
    EXPECT_NE(json::parse(r->body)["error"]["message"].get<std::string>(), "");
  }
  EXPECT_EQ(c.Get("/api/recommend?map_id=99999")->status, 404);
  EXPECT_EQ(c.Get("/api/recommend?map_id=1&experiment_id=99999")->status, 404);
  EXPECT_EQ(c.Get(("/api/recommend?map_id=" + std::to_string(unknown)).c_str())->status, 422);
}

TEST(Recommend, CliPrintsTheSameRankingAndRejectsBadInput) {
  TempDir dir;
  const std::string db = make_database(dir);
  const std::string bin = MPBENCH_BINARY;
  const std::string out = dir.file("out.json");
  ASSERT_EQ(
      std::system(
          (bin + " recommend --db " + db + " --ecs 0.2,0.4,0.5 --k 2 --json > " + out).c_str()),
      0);
  std::ifstream in(out);
  const json r = json::parse(in);
  ASSERT_EQ(r["pairs"].size(), 2u);
  EXPECT_EQ(r["pairs"][0]["frontend"], "jps");
  EXPECT_EQ(r["pairs"][0]["successes"], 19);
  const std::string quiet = " > /dev/null 2>&1";
  EXPECT_NE(std::system((bin + " recommend --db " + db + " --ecs 0.2,0.4" + quiet).c_str()), 0);
  EXPECT_NE(std::system((bin + " recommend --db " + db + quiet).c_str()), 0);
  EXPECT_NE(
      std::system((bin + " recommend --db " + dir.file("missing.db") + " --ecs 0.1,0.1,0.1" + quiet)
                      .c_str()),
      0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing.db")));  // never created
  EXPECT_NE(std::system((bin + " recommend --db " + db + " --map-id 99999" + quiet).c_str()), 0);
  EXPECT_NE(
      std::system(
          (bin + " recommend --db " + db + " --map " + dir.file("none.mpmap") + quiet).c_str()),
      0);
}

}  // namespace
}  // namespace mpb

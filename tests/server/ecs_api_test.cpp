// GET /api/ecs on a real `mpbench serve` over a fixture database: the points against the trials
// the trials API returns, the switch to cells above `bin_above`, the cells against the grid's
// documented formula applied to the points, pages of points that cover every map once, and bad
// queries refused with 400 / 404 naming the parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "server/fixture_server_test.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::body_json;
using testing_support::ServerProcess;
using testing_support::TempDir;

struct EcsApiTestConfig {
  static constexpr const char* db = "ecs.db";
  static constexpr const char* args = "--maps 30 --trials 600 --seed 5";
};
class EcsApiTest : public testing_support::FixtureServerTest<EcsApiTestConfig> {};

TEST_F(EcsApiTest, PointsCountThePairsOfEachMapFromItsTrials) {
  // Reference: per map, the pairs with a trial and those with a successful one.
  std::map<int64_t, std::set<std::string>> ran, succeeded;
  for (const auto& t : trials_) {
    const std::string pair =
        t["frontend"].get<std::string>() + "/" + t["backend"].get<std::string>();
    ran[t["map_id"]].insert(pair);
    if (t["success"].get<bool>()) succeeded[t["map_id"]].insert(pair);
  }
  const json a = get("/api/ecs?experiment_id=1");
  EXPECT_EQ(a["binned"], false);  // 30 maps: below the threshold
  EXPECT_TRUE(a["next_after"].is_null());
  ASSERT_EQ(a["maps"].size(), ran.size());
  for (const auto& m : a["maps"]) {
    const int64_t id = m["id"];
    EXPECT_EQ(m["pairs_total"], ran[id].size()) << id;
    EXPECT_EQ(m["pairs_succeeded"], succeeded[id].size()) << id;
  }
  EXPECT_EQ(get("/api/ecs")["maps"], a["maps"]);  // one experiment: the same counts over all
}

TEST_F(EcsApiTest, CellsAboveTheThresholdFollowTheDocumentedGrid) {
  const json points = get("/api/ecs?experiment_id=1")["maps"];
  const size_t n = points.size();
  EXPECT_EQ(get("/api/ecs?experiment_id=1&bin_above=" + std::to_string(n))["binned"], false);
  const json b = get("/api/ecs?experiment_id=1&bin_above=" + std::to_string(n - 1));
  ASSERT_EQ(b["binned"], true);
  EXPECT_EQ(get("/api/ecs?experiment_id=1&view=bins"), b);
  EXPECT_EQ(b["maps_total"], n);
  EXPECT_EQ(b["grid"]["bins"], json({24, 12}));
  // Bin every point with the formula of docs/api.md and compare cell by cell.
  auto range = [&](const char* f) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& m : points) {
      lo = std::min(lo, m[f].get<double>());
      hi = std::max(hi, m[f].get<double>());
    }
    return std::pair{lo, hi};
  };
  const auto [dlo, dhi] = range("density");
  const auto [clo, chi] = range("clutter");
  EXPECT_EQ(b["grid"]["ranges"], json({{dlo, dhi}, {clo, chi}}));
  auto bin = [](double v, double lo, double hi, int k) {
    return std::min(k - 1, static_cast<int>(std::floor((v - lo) / (hi - lo) * k)));
  };
  std::map<std::pair<std::string, json>, std::pair<int64_t, int64_t>> want;  // count, min id
  for (const auto& m : points) {
    const json index = {bin(m["density"], dlo, dhi, 24), bin(m["clutter"], clo, chi, 12)};
    auto& [count, id] = want[{m["kind"].get<std::string>(), index}];
    id = count == 0 ? m["id"].get<int64_t>() : std::min(id, m["id"].get<int64_t>());
    ++count;
  }
  std::map<std::pair<std::string, json>, std::pair<int64_t, int64_t>> got;
  for (const auto& c : b["cells"]) got[{c["kind"], c["index"]}] = {c["count"], c["id"]};
  EXPECT_EQ(got, want);
  // The 3-D grid: three indexes per cell, every map placed once.
  const json three = get("/api/ecs?experiment_id=1&view=bins&axes=density,clutter,structure");
  EXPECT_EQ(three["grid"]["bins"], json({12, 8, 8}));
  int64_t placed = 0;
  for (const auto& c : three["cells"]) {
    EXPECT_EQ(c["index"].size(), 3u);
    placed += c["count"].get<int64_t>();
  }
  EXPECT_EQ(placed, static_cast<int64_t>(n));
  EXPECT_EQ(get("/api/ecs?view=bins&axes=structure,density&bins=3,2")["grid"]["axes"],
            json({"structure", "density"}));
}

TEST_F(EcsApiTest, PagesOfPointsCoverEveryMapOnce) {
  const json all = get("/api/ecs?experiment_id=1&view=points")["maps"];
  json paged = json::array();
  std::string after = "0";
  for (int page = 0; page < 100; ++page) {
    const json p = get("/api/ecs?experiment_id=1&view=points&limit=7&after=" + after);
    EXPECT_LE(p["maps"].size(), 7u);
    for (const auto& m : p["maps"]) paged.push_back(m);
    if (p["next_after"].is_null()) break;
    after = std::to_string(p["next_after"].get<int64_t>());
  }
  EXPECT_EQ(paged, all);
}

TEST_F(EcsApiTest, BadQueriesAreRefusedNamingTheParameter) {
  for (const char* q :
       {"view=cells", "axes=density", "axes=density,density", "axes=height,clutter", "bins=0,3",
        "bins=65,3", "bins=4", "bins=4,x", "after=3", "limit=10", "view=points&bins=4,4",
        "view=points&limit=0", "view=points&limit=20001", "bin_above=-1", "bin_above=20001"}) {
    auto c = server_->client();
    auto r = c.Get((std::string("/api/ecs?") + q).c_str());
    ASSERT_TRUE(r) << q;
    EXPECT_EQ(r->status, 400) << q << ": " << r->body;
    // The message names the query's last parameter (the one at fault).
    const std::string query = q, last = query.substr(query.rfind('&') + 1);
    const std::string name = last.substr(0, last.find('='));
    const std::string message = json::parse(r->body)["error"]["message"];
    EXPECT_NE(message.find(name), std::string::npos) << q << ": " << message;
  }
  EXPECT_EQ(status("/api/ecs?experiment_id=99"), 404);
}

// The page's answers of an experiment are kept in the database (experiment_cache.hpp): a second
// server serves the stored one; pages of points are not stored.
TEST(EcsStoredAnswers, AFreshServerServesTheStoredScatterOfAnExperiment) {
  TempDir dir;
  const std::string file = dir.file("stored.db");
  const std::string cmd = std::string(MPBENCH_BINARY) + " fixture --db " + file +
                          " --maps 12 --trials 240 --seed 2 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string scatter = "/api/ecs?experiment_id=1";
  json computed;
  {
    ServerProcess first(file, {}, 1);
    auto c = first.client();
    computed = body_json(c.Get(scatter.c_str()));
    ASSERT_EQ(computed["maps"].size(), 12u);
    body_json(c.Get("/api/ecs?experiment_id=1&view=points&limit=5"));
    body_json(c.Get("/api/ecs"));  // all maps: not one experiment's, kept in memory only
  }
  db::Database db(file);
  db.write([&](db::Connection& c) {
    db::Statement keys(c, "SELECT key FROM experiment_results_cache WHERE key LIKE 'ecs:%'");
    std::vector<std::string> stored;
    while (keys.step()) stored.push_back(keys.text(0));
    ASSERT_EQ(stored.size(), 1u);
    EXPECT_EQ(stored[0].rfind("ecs:1:auto:", 0), 0u) << stored[0];
    db::Statement mark(c,
                       "UPDATE experiment_results_cache SET body = '{\"marker\":true}' WHERE "
                       "key LIKE 'ecs:%'");
    mark.run();
  });
  ServerProcess second(file, {}, 1);
  auto c = second.client();
  EXPECT_EQ(body_json(c.Get(scatter.c_str())), json({{"marker", true}}));
  EXPECT_EQ(body_json(c.Get("/api/ecs?experiment_id=1&view=points&limit=12"))["maps"],
            computed["maps"]);
}

// The answer warmer makes a finished experiment's scatter too: stored, and the page's request
// gets exactly that body.
TEST(EcsStoredAnswers, TheWarmerStoresAFinishedExperimentsScatter) {
  TempDir dir;
  const std::string file = dir.file("warm.db");
  const std::string cmd = std::string(MPBENCH_BINARY) + " fixture --db " + file +
                          " --maps 12 --trials 240 --seed 4 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ServerProcess server(file, {}, 1);
  auto c = server.client();
  // Wait for the state, not a time: health says the experiment was warmed.
  ASSERT_TRUE(testing_support::wait_warmed(c)) << "never warmed";
  db::Database db(file);
  const std::string stored = db.read([](db::Connection& k) {
    db::Statement st(k, "SELECT body FROM experiment_results_cache WHERE key LIKE 'ecs:1:auto:%'");
    return st.step() ? st.text(0) : std::string();
  });
  ASSERT_FALSE(stored.empty());
  auto r = c.Get("/api/ecs?experiment_id=1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->body, stored);
}

}  // namespace
}  // namespace mpb

// The plots' endpoints (distributions, success-by-ecs, paired) on a real `mpbench serve` over a
// fixture database: every number recomputed from the trials the trials API returns, and bad
// queries refused with 400 / 404 naming the parameter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "db/temp_dir.hpp"
#include "server/fixture_server_test.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::body_json;
using testing_support::ServerProcess;
using testing_support::TempDir;

struct PlotsApiTestConfig {
  static constexpr const char* db = "plots.db";
  static constexpr const char* args = "--maps 24 --trials 1600 --seed 3";
};
class PlotsApiTest : public testing_support::FixtureServerTest<PlotsApiTestConfig> {
 protected:
  static std::string pair_of(const json& t) {
    return t["frontend"].get<std::string>() + "/" + t["backend"].get<std::string>();
  }
};

// Type-7 quantile of sorted values.
double quantile(const std::vector<double>& s, double p) {
  const double h = (s.size() - 1) * p;
  const auto lo = static_cast<size_t>(h);
  if (lo + 1 >= s.size()) return s.back();
  return s[lo] + (h - lo) * (s[lo + 1] - s[lo]);
}

TEST_F(PlotsApiTest, DistributionEqualsTheTrialsBackEndTimesPerPair) {
  ASSERT_EQ(trials_.size(), 1600u);
  std::map<std::string, std::vector<double>> ok, failed;
  std::map<std::string, int> n, k;
  for (const auto& t : trials_) {
    const std::string p = pair_of(t);
    ++n[p];
    k[p] += t["success"].get<bool>() ? 1 : 0;
    if (t["backend_ms"].is_number())
      (t["success"].get<bool>() ? ok : failed)[p].push_back(t["backend_ms"]);
  }
  const json d = get("/api/experiments/1/distributions?metric=backend_ms");
  EXPECT_EQ(d["metric"], "backend_ms");
  EXPECT_EQ(d["unit"], "ms");
  ASSERT_EQ(d["groups"].size(), n.size());
  for (const auto& g : d["groups"]) {
    const std::string p = g["frontend"].get<std::string>() + "/" + g["backend"].get<std::string>();
    EXPECT_EQ(g["trials"], n[p]) << p;
    EXPECT_EQ(g["successes"], k[p]) << p;
    using Part = std::pair<const char*, std::vector<double>*>;
    for (const auto& [name, values] : {Part{"ok", &ok[p]}, Part{"failed", &failed[p]}}) {
      std::sort(values->begin(), values->end());
      const json& s = g[name];
      ASSERT_EQ(s["n"].get<size_t>(), values->size()) << p << " " << name;
      const auto got = s["values"].get<std::vector<double>>();
      if (s["exact"].get<bool>()) {
        ASSERT_EQ(got.size(), values->size());
        for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], (*values)[i], 1e-9);
      } else {
        ASSERT_EQ(got.size(), d["sketch_size"].get<size_t>());
        for (size_t i = 0; i < got.size(); ++i)
          EXPECT_NEAR(got[i], quantile(*values, i / double(got.size() - 1)), 1e-9);
      }
    }
  }
  // The filter narrows the groups to one back-end.
  const std::string be = trials_.front()["backend"];
  // The answer is a named local: a range-for over a temporary's ["groups"] reads freed memory
  // (the temporary dies before the loop; TSan and ASan report it).
  const json filtered = get("/api/experiments/1/distributions?backend=" + be);
  for (const auto& g : filtered["groups"]) EXPECT_EQ(g["backend"], be);
}

TEST_F(PlotsApiTest, SuccessByEcsBinsAddUpToEachPairsTrialsAndSuccesses) {
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> expected;  // kind, pair
  for (const auto& t : trials_) {
    auto& e = expected[{t["map_kind"], pair_of(t)}];
    ++e.first;
    e.second += t["success"].get<bool>() ? 1 : 0;
  }
  const json s = get("/api/experiments/1/success-by-ecs?bins=4");
  EXPECT_EQ(s["bins"], 4);
  EXPECT_EQ(s["without_ecs"], 0);
  ASSERT_FALSE(s["kinds"].empty());
  for (const auto& kind : s["kinds"])
    for (const char* comp : {"density", "clutter", "structure"}) {
      const json& c = kind["components"][comp];
      EXPECT_LE(c["maps"].size(), 4u);
      int maps = 0;
      for (int m : c["maps"]) maps += m;
      EXPECT_EQ(maps, kind["maps"]);
      for (const auto& p : c["pairs"]) {
        int trials = 0, successes = 0;
        for (int v : p["trials"]) trials += v;
        for (int v : p["successes"]) successes += v;
        const auto& e = expected[{kind["map_kind"], p["frontend"].get<std::string>() + "/" +
                                                        p["backend"].get<std::string>()}];
        EXPECT_EQ(trials, e.first) << kind["map_kind"] << " " << comp;
        EXPECT_EQ(successes, e.second);
      }
    }
}

TEST_F(PlotsApiTest, PairedCountsEqualTheCommonProblemsOfTheTrials) {
  std::set<std::string> pairs;
  for (const auto& t : trials_) pairs.insert(pair_of(t));
  ASSERT_GE(pairs.size(), 2u);
  const std::string a = *pairs.begin(), b = *std::next(pairs.begin());
  // Problem -> (success, frontend_ms) per pair, the first trial of a problem.
  std::map<std::string, std::pair<bool, double>> of_a, of_b;
  for (const auto& t : trials_) {
    const std::string key =
        t["map_uid"].get<std::string>() + "#" + std::to_string(t["problem_index"].get<int>());
    const double v = t["frontend_ms"].is_number() ? t["frontend_ms"].get<double>() : -1;
    if (pair_of(t) == a) of_a.try_emplace(key, t["success"].get<bool>(), v);
    if (pair_of(t) == b) of_b.try_emplace(key, t["success"].get<bool>(), v);
  }
  int problems = 0, both = 0, a_better = 0, ties = 0, b_better = 0;
  for (const auto& [key, va] : of_a) {
    auto it = of_b.find(key);
    if (it == of_b.end()) continue;
    ++problems;
    const auto& vb = it->second;
    if (!(va.first && vb.first)) continue;
    ++both;
    if (va.second < 0 || vb.second < 0) continue;
    if (std::abs(va.second - vb.second) <= 0.01 * std::max(va.second, vb.second))
      ++ties;
    else
      ++(va.second < vb.second ? a_better : b_better);
  }
  ASSERT_GT(problems, 0);
  const json p = get("/api/experiments/1/paired?a=" + a + "&b=" + b + "&metric=frontend_ms");
  EXPECT_EQ(p["problems"], problems);
  EXPECT_EQ(p["success"]["both"], both);
  const json& s = p["success"];
  EXPECT_EQ(s["both"].get<int>() + s["a_only"].get<int>() + s["b_only"].get<int>() +
                s["neither"].get<int>(),
            problems);
  EXPECT_EQ(p["a_better"], a_better);
  EXPECT_EQ(p["ties"], ties);
  EXPECT_EQ(p["b_better"], b_better);
  EXPECT_EQ(p["points"]["a"].size(), p["compared"].get<size_t>());
  // A point cap samples the scatter; the counts stay those of every problem.
  const json capped =
      get("/api/experiments/1/paired?a=" + a + "&b=" + b + "&metric=frontend_ms&points=3");
  EXPECT_EQ(capped["points"]["a"].size(), std::min<size_t>(3, p["compared"]));
  EXPECT_EQ(capped["a_better"], a_better);
}

TEST_F(PlotsApiTest, BadQueriesAreRefusedNamingTheParameter) {
  EXPECT_EQ(status("/api/experiments/1/distributions?metric=seed"), 400);
  EXPECT_EQ(status("/api/experiments/99/distributions"), 404);
  EXPECT_EQ(status("/api/experiments/1/success-by-ecs?bins=0"), 400);
  EXPECT_EQ(status("/api/experiments/1/success-by-ecs?bins=51"), 400);
  EXPECT_EQ(status("/api/experiments/99/success-by-ecs"), 404);
  EXPECT_EQ(status("/api/experiments/1/paired?a=jps&b=jps/gcopter"), 400);
  EXPECT_EQ(status("/api/experiments/1/paired?a=jps/gcopter/x&b=jps/gcopter"), 400);
  EXPECT_EQ(status("/api/experiments/1/paired?a=jps/gcopter&b=jps/altro&tie=0.9"), 400);
  EXPECT_EQ(status("/api/experiments/1/paired?a=jps/gcopter&b=jps/altro&points=-1"), 400);
  EXPECT_EQ(status("/api/experiments/99/paired?a=jps/gcopter&b=jps/altro"), 404);
  auto c = server_->client();
  const json err = body_json(c.Get("/api/experiments/1/distributions?metric=seed"));
  EXPECT_NE(err["error"]["message"].get<std::string>().find("'metric'"), std::string::npos);
}

}  // namespace
}  // namespace mpb

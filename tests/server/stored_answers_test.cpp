// Answers kept in the database (experiment_cache.hpp) on a real `mpbench serve`: a second server
// on the same file serves what the first computed without reading the trials again, a trial
// that lands makes them stale, and trials totals summed from a summary equal the trials listed.
#include <gtest/gtest.h>

#include <cstdlib>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/result_cache.hpp"
#include "mpbench/db/trials.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::body_json;
using testing_support::ServerProcess;
using testing_support::TempDir;

std::string make_fixture(TempDir& dir) {
  const std::string db = dir.file("stored.db");
  const std::string cmd = std::string(MPBENCH_BINARY) + " fixture --db " + db +
                          " --maps 12 --trials 600 --seed 11 > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return db;
}

json get(const ServerProcess& s, const std::string& path) {
  auto c = s.client();
  return body_json(c.Get(path.c_str()));
}

TEST(StoredAnswers, AFreshServerServesTheStoredAnswerUntilATrialOfThatExperimentLands) {
  TempDir dir;
  const std::string file = make_fixture(dir);
  const std::string summary = "/api/experiments/1/summary";
  const std::string distributions = "/api/experiments/1/distributions?metric=duration_s";
  json computed;
  {
    ServerProcess first(file, {}, 1);
    computed = get(first, summary);
    ASSERT_EQ(computed["trials"], 600);
    get(first, distributions);
  }
  // What the first server stored, at the experiment's version (its warmer may have stored the
  // page's other answers too). Its summary is replaced by a marker: a server that answers with
  // the marker read the database, not the trials.
  db::Database db(file);
  const std::string version =
      db.read([](db::Connection& c) { return db::experiment_results_version(c, 1); });
  db.write([&](db::Connection& c) {
    EXPECT_TRUE(db::find_cached_result(c, 1, "summary:1:||||", version));
    EXPECT_TRUE(db::find_cached_result(c, 1, "distributions:1:\n\n:duration_s", version));
    db::Statement mark(c,
                       "UPDATE experiment_results_cache SET body = '{\"marker\":true}' WHERE "
                       "key LIKE 'summary:%'");
    mark.run();
  });

  ServerProcess second(file, {}, 1);
  EXPECT_EQ(get(second, summary), json({{"marker", true}}));
  EXPECT_EQ(get(second, distributions)["experiment_id"], 1);

  // A trial of experiment 1 lands (as a job or an import would write it): the next summary is
  // computed from the trials again, the new one included, and stored in place of the old.
  db.write([&](db::Connection& c) {
    auto t = db::get_trial(c, 1);
    ASSERT_TRUE(t);
    TrialRecord r = t->record;
    r.seed += 1000000;
    ASSERT_TRUE(db::insert_trial(c, 1, std::nullopt, t->map_id, r));
  });
  const json fresh = get(second, summary);
  EXPECT_EQ(fresh["trials"], 601);
  EXPECT_FALSE(fresh.contains("marker"));
  const std::string now =
      db.read([](db::Connection& c) { return db::experiment_results_version(c, 1); });
  EXPECT_NE(now, version);
  db.read([&](db::Connection& c) {
    db::Statement st(c,
                     "SELECT COUNT(*), SUM(version = ?) FROM experiment_results_cache WHERE "
                     "experiment_id = 1");
    st.bind(1, now);
    ASSERT_TRUE(st.step());
    EXPECT_GE(st.int64(0), 1);
    EXPECT_EQ(st.int64(1), st.int64(0));  // the stale answers went with the new store
  });
}

// With the summary at hand the totals of filtered trials pages come from its groups: they must
// equal the number of trials the pages list, for every filter on its columns and success.
TEST(StoredAnswers, TrialsTotalsAfterTheSummaryEqualTheTrialsListed) {
  TempDir dir;
  const std::string file = make_fixture(dir);
  ServerProcess server(file, {}, 1);
  const json s = get(server, "/api/experiments/1/summary");
  ASSERT_GE(s["groups"].size(), 2u);
  std::vector<std::string> kinds = {""}, frontends = {""}, backends = {""};
  for (const auto& k : s["map_kinds"]) kinds.push_back(k);
  for (const auto& k : s["frontends"]) frontends.push_back(k);
  for (const auto& k : s["backends"]) backends.push_back(k);
  int nonempty = 0;
  for (const auto& kind : kinds)
    for (const auto& fe : frontends)
      for (const auto& be : backends)
        for (const char* success : {"", "true", "false"}) {
          std::string q = "/api/experiments/1/trials?limit=10000";
          if (!kind.empty()) q += "&map_kind=" + kind;
          if (!fe.empty()) q += "&frontend=" + fe;
          if (!be.empty()) q += "&backend=" + be;
          if (*success) q += std::string("&success=") + success;
          const json page = get(server, q);
          EXPECT_EQ(page["total"], page["trials"].size()) << q;
          nonempty += !page["trials"].empty();
        }
  EXPECT_GT(nonempty, 20);
}

// The warmer: a server on a database with a finished experiment makes the page's first answers
// by itself (health counts it), stores them at the experiment's version, and serves them: the
// page's own requests get exactly the bodies stored.
TEST(StoredAnswers, AServerWarmsAFinishedExperimentsPageAnswersByItself) {
  TempDir dir;
  const std::string file = make_fixture(dir);
  ServerProcess server(file, {}, 1);
  auto c = server.client();
  // Wait for the state, not a time: health says the experiment was warmed.
  ASSERT_TRUE(testing_support::wait_warmed(c)) << "never warmed";
  const json spec = get(server, "/api/experiments/1")["spec"];
  const std::string a =
      spec["frontends"][0].get<std::string>() + "/" + spec["backends"][0].get<std::string>();
  const std::string b =
      spec["frontends"][0].get<std::string>() + "/" + spec["backends"][1].get<std::string>();
  db::Database db(file);
  const std::string version =
      db.read([](db::Connection& c) { return db::experiment_results_version(c, 1); });
  const std::pair<std::string, std::string> page[] = {
      {"summary:1:||||", "/api/experiments/1/summary"},
      {"distributions:1:\n\n:total_ms", "/api/experiments/1/distributions"},
      {"success-by-ecs:1:\n\n:8", "/api/experiments/1/success-by-ecs"},
  };
  for (const auto& [key, path] : page) {
    const auto stored =
        db.read([&](db::Connection& k) { return db::find_cached_result(k, 1, key, version); });
    ASSERT_TRUE(stored) << key;
    auto r = c.Get(path.c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->body, *stored) << path;
  }
  // The paired comparison of the page's first two pairs, under whatever key its handler uses.
  const std::string paired = db.read([&](db::Connection& k) {
    db::Statement st(k,
                     "SELECT body FROM experiment_results_cache WHERE experiment_id = 1 AND key "
                     "LIKE 'paired:%' AND version = ?");
    st.bind(1, version);
    return st.step() ? st.text(0) : std::string();
  });
  ASSERT_FALSE(paired.empty());
  auto r = c.Get(("/api/experiments/1/paired?a=" + a + "&b=" + b).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->body, paired);
  EXPECT_EQ(json::parse(paired)["a"]["frontend"], spec["frontends"][0]);
}

}  // namespace
}  // namespace mpb

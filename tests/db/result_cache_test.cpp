// Stored answers (result_cache.hpp): found only at the version they were stored at, replaced
// when the experiment's results move on, bounded per experiment, gone with their experiment.
#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/result_cache.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using testing_support::TempDir;

int64_t rows(Connection& c, int64_t experiment_id) {
  Statement st(c, "SELECT COUNT(*) FROM experiment_results_cache WHERE experiment_id = ?");
  st.bind(1, experiment_id);
  st.step();
  return st.int64(0);
}

TEST(ResultCache, AnAnswerIsFoundAtItsVersionOnlyAndAStoreAtANewVersionDropsTheOld) {
  TempDir dir;
  Database db(dir.file("cache.db"));
  db.write([](Connection& c) {
    ExperimentRow a, b;
    a.name = "a";
    b.name = "b";
    const int64_t ea = insert_experiment(c, a), eb = insert_experiment(c, b);
    store_cached_result(c, ea, "summary", "v1", "{\"n\":1}");
    store_cached_result(c, ea, "plots", "v1", "{\"p\":1}");
    store_cached_result(c, eb, "summary", "v1", "{\"other\":1}");
    EXPECT_EQ(find_cached_result(c, ea, "summary", "v1"), "{\"n\":1}");
    EXPECT_EQ(find_cached_result(c, eb, "summary", "v1"), "{\"other\":1}");
    EXPECT_EQ(find_cached_result(c, ea, "summary", "v2"), std::nullopt);
    EXPECT_EQ(find_cached_result(c, ea, "count", "v1"), std::nullopt);
    // The experiment moved on: the new answer replaces the old, and its other stale answers go.
    store_cached_result(c, ea, "summary", "v2", "{\"n\":2}");
    EXPECT_EQ(find_cached_result(c, ea, "summary", "v2"), "{\"n\":2}");
    EXPECT_EQ(find_cached_result(c, ea, "summary", "v1"), std::nullopt);
    EXPECT_EQ(find_cached_result(c, ea, "plots", "v1"), std::nullopt);
    EXPECT_EQ(rows(c, ea), 1);
    EXPECT_EQ(find_cached_result(c, eb, "summary", "v1"), "{\"other\":1}");  // not its business
    // Deleting the experiment deletes its answers.
    ASSERT_TRUE(delete_experiment(c, ea));
    EXPECT_EQ(rows(c, ea), 0);
    EXPECT_EQ(rows(c, eb), 1);
  });
}

TEST(ResultCache, AtMostTheNewestAnswersPerExperimentAreKept) {
  TempDir dir;
  Database db(dir.file("bounded.db"));
  db.write([](Connection& c) {
    ExperimentRow e;
    e.name = "e";
    const int64_t id = insert_experiment(c, e);
    const int64_t n = kMaxCachedResultsPerExperiment + 40;
    for (int64_t k = 0; k < n; ++k)
      store_cached_result(c, id, "key" + std::to_string(k), "v", std::to_string(k));
    EXPECT_EQ(rows(c, id), kMaxCachedResultsPerExperiment);
    EXPECT_EQ(find_cached_result(c, id, "key0", "v"), std::nullopt);
    EXPECT_EQ(find_cached_result(c, id, "key" + std::to_string(n - 1), "v"), std::to_string(n - 1));
    // Storing an old key again makes it the newest.
    store_cached_result(c, id, "key39", "v", "again");
    store_cached_result(c, id, "fresh", "v", "x");
    EXPECT_EQ(find_cached_result(c, id, "key39", "v"), "again");
  });
}

// The version an answer is stored under moves whenever a trial of that experiment lands, so a
// stored answer is never served for trials it did not see.
TEST(ResultCache, TheExperimentsVersionMovesWhenOneOfItsTrialsLands) {
  TempDir dir;
  Database db(dir.file("version.db"));
  db.write([](Connection& c) {
    ExperimentRow e, other;
    e.name = "e";
    other.name = "other";
    const int64_t id = insert_experiment(c, e), oid = insert_experiment(c, other);
    const std::string v0 = experiment_results_version(c, id);
    store_cached_result(c, id, "summary", v0, "{}");
    TrialRecord r;
    r.map_uid = "m";
    r.frontend = "jps";
    r.backend = "gcopter";
    insert_trial(c, oid, std::nullopt, std::nullopt, r);  // another experiment's trial
    EXPECT_EQ(experiment_results_version(c, id), v0);
    EXPECT_EQ(find_cached_result(c, id, "summary", experiment_results_version(c, id)), "{}");
    insert_trial(c, id, std::nullopt, std::nullopt, r);
    const std::string v1 = experiment_results_version(c, id);
    EXPECT_NE(v1, v0);
    EXPECT_EQ(find_cached_result(c, id, "summary", v1), std::nullopt);
  });
}

}  // namespace
}  // namespace mpb::db

// Keyset pages (after = the last id seen) while a writer adds trials: every trial is seen exactly
// once, in id order, whatever the interleaving. No timing: the reader pages until the writer has
// finished and a page comes back empty.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using testing_support::TempDir;

TEST(TrialPages, KeysetPagesCoverEveryTrialOnceWhileTrialsAreInserted) {
  TempDir dir;
  Database db(dir.file("pages.db"));
  ExperimentRow e;
  e.name = "pages";
  const int64_t id = db.write([&](Connection& c) { return insert_experiment(c, e); });
  constexpr int kTrials = 3000;
  std::atomic<bool> written{false};
  std::thread writer([&] {
    for (int batch = 0; batch < kTrials / 30; ++batch)
      db.write([&](Connection& c) {
        TrialInserter inserter(c);
        for (int k = 0; k < 30; ++k) {
          TrialRecord r;
          r.map_uid = "m";
          r.frontend = k % 2 ? "jps" : "rrtstar";
          r.backend = "gcopter";
          r.problem_index = batch * 30 + k;
          inserter.insert(id, std::nullopt, std::nullopt, r);
        }
      });
    written = true;
  });
  std::vector<int64_t> seen;
  TrialFilter page;
  page.limit = 37;
  for (;;) {
    const bool finished_before = written.load();
    auto trials = db.read([&](Connection& c) { return list_trials(c, id, page); });
    for (const auto& t : trials) seen.push_back(t.id);
    if (!trials.empty()) page.after = trials.back().id;
    // Done once a page read after the writer had finished came back short.
    if (finished_before && trials.size() < static_cast<size_t>(page.limit)) break;
  }
  writer.join();
  ASSERT_EQ(seen.size(), static_cast<size_t>(kTrials));
  for (size_t i = 1; i < seen.size(); ++i)
    ASSERT_LT(seen[i - 1], seen[i]) << "out of order at " << i;
  EXPECT_EQ(std::set<int64_t>(seen.begin(), seen.end()).size(), seen.size());
  // The same pages with a filter: exactly the filter's trials, once each.
  TrialFilter jps;
  jps.frontend = "jps";
  jps.limit = 50;
  size_t count = 0;
  for (;;) {
    auto trials = db.read([&](Connection& c) { return list_trials(c, id, jps); });
    for (const auto& t : trials) EXPECT_EQ(t.record.frontend, "jps");
    count += trials.size();
    if (trials.size() < 50) break;
    jps.after = trials.back().id;
  }
  EXPECT_EQ(count, static_cast<size_t>(kTrials / 2));
  jps.after = 0;
  EXPECT_EQ(db.read([&](Connection& c) { return count_trials_matching(c, id, jps); }), kTrials / 2);
  EXPECT_EQ(db.read([&](Connection& c) { return count_trials_matching(c, id, TrialFilter{}); }),
            kTrials);
}

}  // namespace
}  // namespace mpb::db

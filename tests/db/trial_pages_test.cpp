// Keyset pages (after = the last id seen) while a writer adds trials: every trial is seen exactly
// once, in id order, whatever the interleaving. No timing: the reader pages until the writer has
// finished and a page comes back empty.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <set>
#include <thread>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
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

// The filtered totals (built from the filter's present terms only) equal a count of the trials
// themselves, and the pages list exactly those trials in id order, for every combination of
// filters, including a map, success and after.
TEST(TrialPages, FilteredTotalsCountTheFiltersTrials) {
  TempDir dir;
  Database db(dir.file("totals.db"));
  ExperimentRow e, other;
  e.name = "totals";
  other.name = "other";
  std::vector<std::pair<int64_t, TrialRecord>> stored;  // (id, record) of experiment e
  std::map<std::string, int64_t> maps;
  const int64_t id = db.write([&](Connection& c) {
    const int64_t eid = insert_experiment(c, e), oid = insert_experiment(c, other);
    TrialInserter inserter(c);
    const char* uids[] = {"m0", "m1", "m2"};
    for (const char* uid : uids) {
      MapRow m;
      m.uid = uid;
      m.kind = "maze";
      maps[uid] = upsert_map(c, m);
    }
    for (int k = 0; k < 240; ++k) {
      TrialRecord r;
      r.map_uid = uids[k % 3];
      r.map_kind = k % 4 < 2 ? "maze" : "obstacle";
      r.frontend = k % 5 < 2 ? "jps" : "rrtstar";
      r.backend = k % 7 < 3 ? "gcopter" : "altro";
      r.success = k % 3 == 1;
      r.problem_index = k;
      const auto tid = inserter.insert(eid, std::nullopt, maps[r.map_uid], r);
      stored.emplace_back(*tid, r);
      inserter.insert(oid, std::nullopt, maps[r.map_uid], r);  // must not be counted
    }
    return eid;
  });
  int combinations = 0;
  for (const char* kind : {"", "maze"})
    for (const char* fe : {"", "jps"})
      for (const char* be : {"", "altro"})
        for (int success = -1; success <= 1; ++success)
          for (const char* map : {"", "m1"})
            for (int64_t after : {int64_t{0}, stored[100].first}) {
              TrialFilter f;
              f.map_kind = kind;
              f.frontend = fe;
              f.backend = be;
              if (success >= 0) f.success = success == 1;
              if (*map) f.map_id = maps[map];
              f.after = after;
              std::vector<int64_t> ids;  // the filter's trials, in id order
              for (const auto& [tid, r] : stored)
                if ((f.map_kind.empty() || r.map_kind == f.map_kind) &&
                    (f.frontend.empty() || r.frontend == f.frontend) &&
                    (f.backend.empty() || r.backend == f.backend) &&
                    (!f.success || r.success == *f.success) && (!*map || r.map_uid == map) &&
                    tid > after)
                  ids.push_back(tid);
              const auto expected = static_cast<int64_t>(ids.size());
              EXPECT_EQ(db.read([&](Connection& c) { return count_trials_matching(c, id, f); }),
                        expected)
                  << kind << "/" << fe << "/" << be << "/" << success << "/" << map << "/" << after;
              // The pages list the same trials in id order (with a map: through its index).
              f.limit = 7;
              std::vector<int64_t> listed;
              for (f.offset = 0;; f.offset += f.limit) {
                const auto page = db.read([&](Connection& c) { return list_trials(c, id, f); });
                for (const auto& t : page) listed.push_back(t.id);
                if (page.size() < static_cast<size_t>(f.limit)) break;
              }
              EXPECT_EQ(listed, ids)
                  << kind << "/" << fe << "/" << be << "/" << success << "/" << map << "/" << after;
              ++combinations;
            }
  EXPECT_EQ(combinations, 96);
}

}  // namespace
}  // namespace mpb::db

// The SQL aggregates of db/summary.hpp against the reference summary (reference_summary.hpp) on
// seeded random records: the same Tables I and II and failure table, with and without filters,
// from a database file and from result records alone.
#include "mpbench/db/summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "db/reference_summary.hpp"
#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/import.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using nlohmann::json;
using testing_support::reference_summary;
using testing_support::TempDir;

// Equal JSON, numbers to a relative 1e-9 (sums run in another order in SQL).
::testing::AssertionResult same(const json& a, const json& b, const std::string& path = "") {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (std::fabs(x - y) <= 1e-9 * std::max({1.0, std::fabs(x), std::fabs(y)}))
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << path << ": " << a << " != " << b;
  }
  if (a.type() != b.type())
    return ::testing::AssertionFailure() << path << ": " << a.dump() << " != " << b.dump();
  if (a.is_array()) {
    if (a.size() != b.size())
      return ::testing::AssertionFailure()
             << path << ": " << a.size() << " vs " << b.size() << " entries\n"
             << a.dump() << "\n"
             << b.dump();
    for (size_t i = 0; i < a.size(); ++i)
      if (auto r = same(a[i], b[i], path + "[" + std::to_string(i) + "]"); !r) return r;
    return ::testing::AssertionSuccess();
  }
  if (a.is_object()) {
    if (a.size() != b.size())
      return ::testing::AssertionFailure() << path << ": keys " << a.dump() << " vs " << b.dump();
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return ::testing::AssertionFailure() << path << "." << k << " missing";
      if (auto r = same(v, b[k], path + "." + k); !r) return r;
    }
    return ::testing::AssertionSuccess();
  }
  if (a == b) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << path << ": " << a.dump() << " != " << b.dump();
}

// Records of the pipeline's shape with every outcome: front-end failures, back-end failures
// with detailed reasons, collisions, metrics sometimes missing even on success.
std::vector<TrialRecord> random_records(uint64_t seed, int maps, int trials) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const char* kinds[] = {"obstacle", "maze", "real"};
  const char* frontends[] = {"rrtstar", "jps", "mpl"};
  const char* backends[] = {"gcopter", "altro"};
  const char* reasons[] = {"timeout", "no_path: search exhausted", "infeasible: corridor violated",
                           "infeasible", "collision: first contact at t = 1.20 s"};
  std::vector<TrialRecord> out;
  for (int t = 0; t < trials; ++t) {
    TrialRecord r;
    const int m = static_cast<int>(rng() % maps);
    r.experiment = "random";
    r.map_uid = "map-" + std::to_string(m);
    r.map_kind = kinds[m % 3];
    r.problem_index = t;
    r.frontend = frontends[rng() % 3];
    r.backend = backends[rng() % 2];
    r.seed = t;
    r.frontend_success = u(rng) < 0.8;
    r.frontend_ms = u(rng) < 0.95 ? std::optional<double>(200 * u(rng)) : std::nullopt;
    if (*r.frontend_success) {
      r.corridor_ms = u(rng) < 0.9 ? std::optional<double>(3 * u(rng)) : std::nullopt;
      r.backend_ms = 100 * u(rng);
      r.success = u(rng) < 0.7;
    }
    if (r.success) {
      for (const auto& f : trial_fields())
        if (f.role == FieldRole::mean)
          r.*std::get<OptReal TrialRecord::*>(f.member) =
              u(rng) < 0.9 ? std::optional<double>(1e3 * u(rng)) : std::nullopt;
    } else {
      const char* late[] = {"backend", "collision", "flight"};  // flight: the simulator's check
      r.failure_stage = *r.frontend_success ? late[rng() % 3] : "frontend";
      r.failure_reason = reasons[rng() % 5];
    }
    out.push_back(std::move(r));
  }
  return out;
}

class SummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = std::make_unique<Database>(dir_.file("s.db"));
    records_ = random_records(17, 30, 3000);
    db_->write([&](Connection& c) {
      ExperimentRow e;
      e.name = "random";
      id_ = insert_experiment(c, e);
      ExperimentRow other;  // trials of another experiment must not leak in
      other.name = "other";
      other_ = insert_experiment(c, other);
      TrialInserter inserter(c);
      for (const auto& r : records_) {
        MapRow m;
        m.uid = r.map_uid;
        m.kind = r.map_kind;
        map_ids_[r.map_uid] = upsert_map(c, m);
        inserter.insert(id_, std::nullopt, map_ids_[r.map_uid], r);
      }
      for (const auto& r : random_records(5, 4, 200))
        inserter.insert(other_, std::nullopt, std::nullopt, r);
    });
  }
  std::vector<TrialRecord> where(const std::function<bool(const TrialRecord&)>& keep) const {
    std::vector<TrialRecord> out;
    for (const auto& r : records_)
      if (keep(r)) out.push_back(r);
    return out;
  }
  json sql(const TrialFilter& f = {}) {
    return db_->read([&](Connection& c) { return experiment_summary(c, id_, f); });
  }
  TempDir dir_;
  std::unique_ptr<Database> db_;
  std::vector<TrialRecord> records_;
  std::map<std::string, int64_t> map_ids_;
  int64_t id_ = 0, other_ = 0;
};

TEST_F(SummaryTest, SqlEqualsTheReferenceOnRandomRecords) {
  const json expected = reference_summary(records_);
  ASSERT_EQ(expected["trials"], 3000);
  EXPECT_TRUE(same(sql(), expected));
  // The reference is not trivially empty: every table has rows and means.
  EXPECT_EQ(expected["success"].size(), 9u);
  EXPECT_GT(expected["failures"].size(), 10u);
  EXPECT_TRUE(expected["performance"][0]["backends"]["gcopter"]["duration_s"].is_number());
}

TEST_F(SummaryTest, TableTwoCarriesThePapersColumnsAndFlightFailures) {
  const json s = sql();
  // The paper's Table II columns by their definitions (docs/simulator.md): trajectory time,
  // jerk integral, time-mean tracking error, and RPM^3 as the integral of the rotor speeds cubed.
  const json& cell = s["performance"][0]["backends"]["gcopter"];
  for (const char* key : {"total_ms", "duration_s", "jerk_integral", "tracking_error_m",
                          "rotor_cubed_integral", "rpm3_mean"})
    EXPECT_TRUE(cell[key].is_number()) << key;
  bool flight = false;
  for (const auto& f : s["failures"]) flight |= f["stage"] == "flight";
  EXPECT_TRUE(flight);
}

TEST_F(SummaryTest, FiltersNarrowToTheSameTrialsAsTheReference) {
  TrialFilter maze;
  maze.map_kind = "maze";
  EXPECT_TRUE(
      same(sql(maze), reference_summary(where([](auto& r) { return r.map_kind == "maze"; }))));
  TrialFilter pair;
  pair.frontend = "jps";
  pair.backend = "altro";
  EXPECT_TRUE(same(sql(pair), reference_summary(where([](auto& r) {
                     return r.frontend == "jps" && r.backend == "altro";
                   }))));
  TrialFilter failed;  // a filter the summary's index does not lead with
  failed.success = false;
  failed.frontend = "mpl";
  EXPECT_TRUE(same(sql(failed), reference_summary(where(
                                    [](auto& r) { return !r.success && r.frontend == "mpl"; }))));
  TrialFilter one_map;
  one_map.map_id = map_ids_.at("map-4");
  EXPECT_TRUE(
      same(sql(one_map), reference_summary(where([](auto& r) { return r.map_uid == "map-4"; }))));
}

// A trials page's total summed from a summary's groups equals COUNT(*) of the same filter, for
// every filter on the summary's columns and success, from the whole experiment's summary and
// from the summary of the filter's own columns; a filter the summary cannot tell is refused.
TEST_F(SummaryTest, CountsFromTheSummaryEqualCountingTheTrials) {
  int checked = 0;
  for (const char* kind : {"", "maze", "obstacle", "none"})
    for (const char* fe : {"", "jps", "mpl", "rrtstar"})
      for (const char* be : {"", "gcopter", "altro"})
        for (int success = -1; success <= 1; ++success) {
          TrialFilter f;
          f.map_kind = kind;
          f.frontend = fe;
          f.backend = be;
          if (success >= 0) f.success = success == 1;
          const int64_t expected =
              db_->read([&](Connection& c) { return count_trials_matching(c, id_, f); });
          TrialFilter columns;
          columns.map_kind = kind;
          columns.frontend = fe;
          columns.backend = be;
          for (const TrialFilter& of : {TrialFilter{}, columns, f}) {
            EXPECT_EQ(count_from_summary(sql(of), of, f), expected)
                << kind << "/" << fe << "/" << be << "/" << success;
            ++checked;
          }
        }
  EXPECT_EQ(checked, 4 * 4 * 3 * 3 * 3);
  TrialFilter maze, jps, one_map;
  maze.map_kind = "maze";
  jps.frontend = "jps";
  one_map.map_id = map_ids_.at("map-4");
  EXPECT_EQ(count_from_summary(sql(maze), maze, jps), std::nullopt);  // obstacle's jps missing
  EXPECT_EQ(count_from_summary(sql(), {}, one_map), std::nullopt);
  EXPECT_GT(*count_from_summary(sql(), {}, maze), 0);
}

TEST_F(SummaryTest, ResultRecordsWithoutADatabaseGiveTheSameSummary) {
  EXPECT_TRUE(same(summarize_records(records_), reference_summary(records_)));
}

// A bulk import (indexes and the trial-count trigger dropped, built once at the end) leaves the
// same database as trial-by-trial inserts: the same summary, counts, index definitions and
// trigger, so later imports and inserts go on as usual.
TEST_F(SummaryTest, BulkImportLeavesTheSameDatabaseAsInsertsOneByOne) {
  auto schema = [](Connection& c) {
    std::vector<std::string> out;
    Statement st(c,
                 "SELECT type || ' ' || name || ' ' || COALESCE(sql, '') FROM sqlite_master "
                 "WHERE tbl_name = 'trials' ORDER BY name");
    while (st.step()) out.push_back(st.text(0));
    return out;
  };
  auto trial_count = [](Connection& c) {
    Statement st(c, "SELECT trial_count FROM experiments WHERE name = 'random'");
    return st.step() ? st.int64(0) : -1;
  };
  Database bulk(dir_.file("bulk.db"));
  const auto before = bulk.read(schema);
  const auto first = records_.size() / 2;
  ImportCounts n = bulk.write([&](Connection& c) {
    EXPECT_TRUE(worth_bulk_loading(c, 1));  // an empty table
    ResultImporter importer(c, "random", /*bulk=*/true);
    for (size_t i = 0; i < first; ++i) importer.add(records_[i]);
    importer.add(records_[0]);  // a duplicate is still found without the other indexes
    return importer.finish();
  });
  EXPECT_EQ(n.added, static_cast<int64_t>(first));
  EXPECT_EQ(n.duplicates, 1);
  EXPECT_EQ(bulk.read(schema), before);
  EXPECT_EQ(bulk.read(trial_count), static_cast<int64_t>(first));
  // The rest one by one: the trigger counts again, and the summary is the reference's.
  bulk.write([&](Connection& c) {
    EXPECT_FALSE(worth_bulk_loading(c, static_cast<int64_t>(first) - 1));
    ResultImporter importer(c, "random");
    for (size_t i = first; i < records_.size(); ++i) importer.add(records_[i]);
    importer.finish();
  });
  EXPECT_EQ(bulk.read(trial_count), static_cast<int64_t>(records_.size()));
  const int64_t id = bulk.read([](Connection& c) { return *find_experiment_id(c, "random"); });
  EXPECT_TRUE(same(bulk.read([&](Connection& c) { return experiment_summary(c, id); }),
                   reference_summary(records_)));
}

TEST(Summary, EmptyExperimentHasEmptyTables) {
  TempDir dir;
  Database db(dir.file("e.db"));
  ExperimentRow e;
  e.name = "empty";
  const int64_t id = db.write([&](Connection& c) { return insert_experiment(c, e); });
  const json s = db.read([&](Connection& c) { return experiment_summary(c, id); });
  EXPECT_TRUE(same(s, reference_summary({})));
  EXPECT_EQ(s["trials"], 0);
}

}  // namespace
}  // namespace mpb::db

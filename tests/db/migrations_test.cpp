#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/migrations.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using testing_support::TempDir;

std::vector<std::string> tables(Connection& c) {
  Statement st(c,
               "SELECT name FROM sqlite_master WHERE type='table' AND name NOT LIKE 'sqlite_%' "
               "ORDER BY name");
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.text(0));
  return out;
}

TEST(Migrations, FromEmptyReachLatestVersionWithEveryTable) {
  TempDir dir;
  Connection c(dir.file("a.db"));
  EXPECT_EQ(schema_version(c), 0);
  EXPECT_EQ(migrate(c), latest_schema_version());
  EXPECT_EQ(schema_version(c), latest_schema_version());
  const std::vector<std::string> expected = {"api_tokens",
                                             "ecs",
                                             "experiment_results_cache",
                                             "experiments",
                                             "json_values",
                                             "maps",
                                             "problems",
                                             "schema_version",
                                             "studies",
                                             "study_trials",
                                             "trajectories",
                                             "trial_tasks",
                                             "trials"};
  EXPECT_EQ(tables(c), expected);
}

TEST(Migrations, ReopenIsIdempotent) {
  TempDir dir;
  { Database db(dir.file("a.db")); }
  Connection c(dir.file("a.db"));
  EXPECT_EQ(migrate(c), 0);
  EXPECT_EQ(schema_version(c), latest_schema_version());
  Statement st(c, "SELECT COUNT(*) FROM schema_version");
  st.step();
  EXPECT_EQ(st.int64(0), latest_schema_version());
  Database again(dir.file("a.db"));  // and through Database, twice
  EXPECT_EQ(again.read([](Connection& k) { return schema_version(k); }), latest_schema_version());
}

// A version-1 database (34 columns and the line as JSON) keeps its trials, now typed: every
// field read from the stored line, the trajectory still attached to its trial.
TEST(Migrations, Version1TrialsAreRebuiltFromTheirLines) {
  TempDir dir;
  {
    Connection c(dir.file("a.db"));
    ASSERT_EQ(migrate_to(c, 1), 1);
    c.exec(
        "INSERT INTO experiments (id, name, spec, status, created) VALUES "
        "(3, 'old', '{}', 'done', 'now')");
    const nlohmann::json line = {
        {"experiment", "old"},        {"map_uid", "maze-1"}, {"map_kind", "maze"},
        {"map_params", {{"p", 0.5}}}, {"problem_index", 2},  {"frontend", "jps"},
        {"backend", "gcopter"},       {"seed", 99},          {"success", true},
        {"frontend_ms", 1.25},        {"start", {1, 2, 3}},  {"ecs", {{"density", 0.1}}},
        {"sim_diverged", false}};
    Statement st(c,
                 "INSERT INTO trials (id, experiment_id, map_uid, problem_index, frontend, "
                 "backend, seed, success, frontend_ms, line) VALUES (7, 3, 'maze-1', 2, 'jps', "
                 "'gcopter', 99, 1, 1.25, ?)");
    st.bind(1, line.dump()).run();
    c.exec("INSERT INTO trajectories VALUES (7, 2, x'00')");
  }
  Database db(dir.file("a.db"));
  auto t = db.read([](Connection& c) { return get_trial(c, 7); });
  ASSERT_TRUE(t);
  EXPECT_EQ(t->experiment_id, 3);
  EXPECT_EQ(t->record.experiment, "old");
  EXPECT_EQ(t->record.map_params, nlohmann::json({{"p", 0.5}}));
  EXPECT_EQ(t->record.problem_index, 2);
  EXPECT_EQ(t->record.seed, 99);
  EXPECT_TRUE(t->record.success);
  EXPECT_EQ(t->record.frontend_ms, 1.25);
  EXPECT_EQ(t->record.start, (std::array<double, 3>{1, 2, 3}));
  ASSERT_TRUE(t->record.ecs);
  EXPECT_DOUBLE_EQ(t->record.ecs->density, 0.1);
  EXPECT_EQ(t->record.sim_diverged, false);  // written before, never stored: now a column
  EXPECT_FALSE(t->record.goal);
  // The experiment's trial count (migration 3) counts the old trial, and follows new ones.
  EXPECT_EQ(db.read([](Connection& c) { return get_experiment(c, 3)->done_trials; }), 1);
  TrialRecord more = t->record;
  more.seed = 100;
  db.write([&](Connection& c) { insert_trial(c, 3, std::nullopt, std::nullopt, more); });
  EXPECT_EQ(db.read([](Connection& c) { return get_experiment(c, 3)->done_trials; }), 2);
  db.read([](Connection& c) {
    Statement st(c, "SELECT COUNT(*) FROM trajectories WHERE trial_id = 7");
    st.step();
    EXPECT_EQ(st.int64(0), 1);
    Statement fk(c, "PRAGMA foreign_key_check");
    EXPECT_FALSE(fk.step());
  });
}

// A field added to the record later becomes a column of an existing database when it opens.
TEST(Migrations, MissingRecordColumnsAreAddedOnOpen) {
  TempDir dir;
  { Database db(dir.file("a.db")); }
  {
    Connection c(dir.file("a.db"));
    c.exec("ALTER TABLE trials DROP COLUMN sim_diverged");
  }
  Database db(dir.file("a.db"));
  db.read([](Connection& c) {
    Statement st(c, "SELECT COUNT(*) FROM pragma_table_info('trials') WHERE name = 'sim_diverged'");
    st.step();
    EXPECT_EQ(st.int64(0), 1);
  });
}

// An index of an older build (fewer columns) is rebuilt to this build's definition on open.
TEST(Migrations, AnIndexWithAnOlderDefinitionIsRebuiltOnOpen) {
  TempDir dir;
  auto definition = [](Connection& c) {
    Statement st(c, "SELECT sql FROM sqlite_master WHERE name = 'trials_summary'");
    return st.step() ? st.text(0) : std::string();
  };
  std::string wanted;
  {
    Database db(dir.file("a.db"));
    wanted = db.read(definition);
  }
  {
    Connection c(dir.file("a.db"));
    c.exec("DROP INDEX trials_summary");
    c.exec("CREATE INDEX trials_summary ON trials(experiment_id, map_kind)");
  }
  Database db(dir.file("a.db"));
  EXPECT_EQ(db.read(definition), wanted);
  EXPECT_NE(wanted.find("map_uid"), std::string::npos) << wanted;
}

TEST(Migrations, RefusesANewerSchema) {
  TempDir dir;
  {
    Database db(dir.file("a.db"));
    db.write([](Connection& c) {
      Statement(c, "INSERT INTO schema_version VALUES (99, 'future')").run();
    });
  }
  EXPECT_THROW(Database(dir.file("a.db")), DbError);
}

TEST(Migrations, WalModeAndForeignKeysAreOn) {
  TempDir dir;
  Database db(dir.file("a.db"));
  db.read([](Connection& c) {
    Statement mode(c, "PRAGMA journal_mode");
    ASSERT_TRUE(mode.step());
    EXPECT_EQ(mode.text(0), "wal");
    Statement fk(c, "PRAGMA foreign_keys");
    ASSERT_TRUE(fk.step());
    EXPECT_EQ(fk.int64(0), 1);
  });
}

}  // namespace
}  // namespace mpb::db

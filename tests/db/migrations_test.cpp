#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/migrations.hpp"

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
  const std::vector<std::string> expected = {"api_tokens",   "ecs",         "experiments",
                                             "maps",         "problems",    "schema_version",
                                             "trajectories", "trial_tasks", "trials"};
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

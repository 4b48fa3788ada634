// `mpbench fixture` fills the database from the trial record's field table: every column of the
// trials table has values, and the trials read back as records of the pipeline's shape.
#include <gtest/gtest.h>

#include <cstdlib>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/trial_schema.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using testing_support::TempDir;

TEST(Fixture, FillsEveryColumnOfTheTrialRecord) {
  TempDir dir;
  const std::string path = dir.file("fixture.db");
  const std::string cmd =
      std::string(MPBENCH_BINARY) + " fixture --db " + path + " --maps 6 --trials 120 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  Database db(path);
  db.read([](Connection& c) {
    Statement n(c, "SELECT COUNT(*) FROM trials");
    n.step();
    EXPECT_EQ(n.int64(0), 120);
    for (const auto& col : trial_sql_columns()) {
      if (col.name == "budget_iters") continue;  // the fixture's budget is the paper's 200 ms
      Statement st(c, "SELECT COUNT(" + col.name + ") FROM trials");
      st.step();
      EXPECT_GT(st.int64(0), 0) << col.name << " is never filled by the fixture";
    }
    // Pipeline shape: a failed front-end leaves the back-end stage empty; successes have metrics.
    TrialFilter all;
    all.limit = 1000;
    size_t successes = 0;
    for (const auto& t : list_trials(c, 1, all)) {
      if (t.record.frontend_success == false) {
        EXPECT_FALSE(t.record.backend_ms);
      }
      if (t.record.success) {
        ++successes;
        EXPECT_TRUE(t.record.duration_s);
        EXPECT_EQ(t.record.failure_stage, "");
      }
      EXPECT_TRUE(t.record.frontend_params.is_object());
    }
    EXPECT_GT(successes, 0u);
  });
}

}  // namespace
}  // namespace mpb::db

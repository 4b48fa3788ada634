// Round trips of every repository on a real SQLite file.
#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/tasks.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using nlohmann::json;
using testing_support::TempDir;

MapRow sample_map(const std::string& uid) {
  MapRow m;
  m.uid = uid;
  m.name = "m-" + uid;
  m.kind = "maze";
  m.params = {{"p", 0.25}, {"cell", 1.0}};
  m.seed = 42;
  m.origin = {0, 0, 0};
  m.size = {10, 6, 3};
  m.resolution = 0.1;
  m.dims = {100, 60, 30};
  m.encoding = "mpmap";
  m.data = std::string("\x00\x01\x02 binary", 10);
  m.ecs = EcsRow{0.1, 0.3, 0.5, 0.2, 1000, 100};
  return m;
}

TrialRecord sample_record(const std::string& map_uid, int problem, const std::string& fe,
                          const std::string& be, bool success) {
  TrialRecord r;
  r.experiment = "t";
  r.map_uid = map_uid;
  r.map_kind = "maze";
  r.map_params = {{"p", 0.25}};
  r.map_seed = 42;
  r.ecs = EcsValue{0.1, 0.3, 0.5};
  r.problem_index = problem;
  r.start = std::array<double, 3>{1, 1, 1};
  r.goal = std::array<double, 3>{9, 5, 1};
  r.frontend = fe;
  r.backend = be;
  r.seed = 7;
  r.frontend_params = {{"heuristic", "octile"}};
  r.frontend_success = true;
  r.frontend_ms = 1.5;
  r.corridor_ms = 0.5;
  r.backend_ms = 10.0;
  r.success = success;
  r.failure_stage = success ? "" : "backend";
  r.failure_reason = success ? "" : "infeasible";
  r.duration_s = 4.0;
  if (success) r.jerk_integral = 2.0;
  return r;
}

TEST(MapRepository, RoundTripWithEcsAndBlob) {
  TempDir dir;
  Database db(dir.file("a.db"));
  MapRow m = sample_map("maze-42-abc");
  const int64_t id = db.write([&](Connection& c) { return upsert_map(c, m); });
  EXPECT_GT(id, 0);
  auto got = db.read([&](Connection& c) { return get_map(c, id, true); });
  ASSERT_TRUE(got);
  EXPECT_EQ(got->uid, m.uid);
  EXPECT_EQ(got->kind, "maze");
  EXPECT_EQ(got->params, m.params);
  EXPECT_EQ(got->seed, 42);
  EXPECT_EQ(got->dims, m.dims);
  EXPECT_EQ(got->size, m.size);
  EXPECT_EQ(got->data, m.data);
  ASSERT_TRUE(got->ecs);
  EXPECT_DOUBLE_EQ(got->ecs->clutter, 0.3);
  EXPECT_EQ(got->ecs->occupied, 100);
  // Without with_data the blob is not read.
  EXPECT_TRUE(db.read([&](Connection& c) { return get_map(c, id); })->data.empty());
}

TEST(MapRepository, SameUidIsStoredOnce) {
  TempDir dir;
  Database db(dir.file("a.db"));
  MapRow a = sample_map("u1"), b = sample_map("u1"), c2 = sample_map("u2");
  c2.kind = "obstacle";
  db.write([&](Connection& c) {
    EXPECT_EQ(upsert_map(c, a), upsert_map(c, b));
    upsert_map(c, c2);
  });
  db.read([&](Connection& c) {
    EXPECT_EQ(count_maps(c), 2);
    EXPECT_EQ(count_maps(c, "obstacle"), 1);
    auto page = list_maps(c, MapFilter{"maze", 10, 0});
    ASSERT_EQ(page.size(), 1u);
    EXPECT_EQ(page[0].uid, "u1");
    EXPECT_FALSE(get_map(c, 999));
  });
}

TEST(ExperimentRepository, RoundTripStatusAndDelete) {
  TempDir dir;
  Database db(dir.file("a.db"));
  ExperimentRow e;
  e.name = "smoke";
  e.spec = {{"name", "smoke"}, {"seed", 1}};
  e.owner = "alice";
  e.total_trials = 4;
  const int64_t id = db.write([&](Connection& c) { return insert_experiment(c, e); });
  auto got = db.read([&](Connection& c) { return get_experiment(c, id); });
  ASSERT_TRUE(got);
  EXPECT_EQ(got->name, "smoke");
  EXPECT_EQ(got->spec, e.spec);
  EXPECT_EQ(got->status, "queued");
  EXPECT_EQ(got->owner, "alice");
  EXPECT_FALSE(got->started);
  EXPECT_EQ(got->total_trials, 4);
  db.write([&](Connection& c) { set_experiment_status(c, id, "running"); });
  got = db.read([&](Connection& c) { return get_experiment(c, id); });
  EXPECT_TRUE(got->started);
  EXPECT_FALSE(got->finished);
  db.write([&](Connection& c) { set_experiment_status(c, id, "failed", std::string("boom")); });
  got = db.read([&](Connection& c) { return get_experiment(c, id); });
  EXPECT_EQ(got->status, "failed");
  EXPECT_TRUE(got->finished);
  EXPECT_EQ(got->error.value_or(""), "boom");
  auto j = experiment_to_json(*got);
  EXPECT_EQ(j["progress"]["total"], 4);
  EXPECT_EQ(db.read([&](Connection& c) { return find_experiment_id(c, "smoke"); }), id);
  EXPECT_TRUE(db.write([&](Connection& c) { return delete_experiment(c, id); }));
  EXPECT_FALSE(db.read([&](Connection& c) { return get_experiment(c, id); }));
}

TEST(ProblemRepository, RoundTrip) {
  TempDir dir;
  Database db(dir.file("a.db"));
  ExperimentRow e;
  e.name = "p";
  MapRow m = sample_map("u");
  db.write([&](Connection& c) {
    insert_experiment(c, e);
    upsert_map(c, m);
    put_problem(c, e.id, ProblemRow{m.id, 0, 1, {1, 2, 3}, {4, 5, 6}});
  });
  auto ps = db.read([&](Connection& c) { return list_problems(c, e.id); });
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].problem_index, 1);
  EXPECT_EQ(ps[0].goal[2], 6);
}

TEST(TaskQueue, LeaseCompleteCancelAndRequeue) {
  TempDir dir;
  Database db(dir.file("a.db"));
  ExperimentRow e;
  e.name = "q";
  std::vector<TaskRow> tasks(3);
  for (int i = 0; i < 3; ++i) tasks[i].problem_index = i;
  db.write([&](Connection& c) {
    insert_experiment(c, e);
    insert_tasks(c, e.id, tasks);
  });
  auto t0 = db.write([](Connection& c) { return lease_task(c, "w1", 60); });
  ASSERT_TRUE(t0);
  EXPECT_EQ(t0->task_index, 0);
  EXPECT_EQ(t0->state, "running");
  EXPECT_EQ(t0->attempts, 1);
  EXPECT_FALSE(db.write([&](Connection& c) { return complete_task(c, t0->id, "w2"); }));
  EXPECT_TRUE(db.write([&](Connection& c) { return complete_task(c, t0->id, "w1"); }));
  auto t1 = db.write([](Connection& c) { return lease_task(c, "w1", 60); });
  ASSERT_TRUE(t1);
  EXPECT_EQ(t1->task_index, 1);
  // A crash leaves t1 running: requeue makes it leasable again, attempts count up.
  EXPECT_EQ(db.write([](Connection& c) { return requeue_running(c); }), 1);
  auto again = db.write([](Connection& c) { return lease_task(c, "w9", 60); });
  ASSERT_TRUE(again);
  EXPECT_EQ(again->id, t1->id);
  EXPECT_EQ(again->attempts, 2);
  EXPECT_EQ(db.write([&](Connection& c) { return cancel_tasks(c, e.id); }), 2);
  EXPECT_FALSE(db.write([&](Connection& c) { return complete_task(c, again->id, "w9"); }));
  auto n = db.read([&](Connection& c) { return count_tasks(c, e.id); });
  EXPECT_EQ(n.done, 1);
  EXPECT_EQ(n.cancelled, 2);
  EXPECT_EQ(n.queued + n.running, 0);
  EXPECT_FALSE(db.write([](Connection& c) { return lease_task(c, "w1", 60); }));
}

TEST(TrialRepository, RoundTripKeepsTheRecordAndRefusesDuplicates) {
  TempDir dir;
  Database db(dir.file("a.db"));
  ExperimentRow e;
  e.name = "t";
  MapRow m = sample_map("maze-1");
  db.write([&](Connection& c) {
    insert_experiment(c, e);
    upsert_map(c, m);
  });
  const TrialRecord record = sample_record("maze-1", 0, "jps", "gcopter", true);
  auto id =
      db.write([&](Connection& c) { return insert_trial(c, e.id, std::nullopt, m.id, record); });
  ASSERT_TRUE(id);
  auto dup =
      db.write([&](Connection& c) { return insert_trial(c, e.id, std::nullopt, m.id, record); });
  EXPECT_FALSE(dup);
  auto got = db.read([&](Connection& c) { return get_trial(c, *id); });
  ASSERT_TRUE(got);
  EXPECT_EQ(got->map_id, m.id);
  EXPECT_EQ(got->experiment_id, e.id);
  EXPECT_EQ(to_json(got->record), to_json(record));  // every field, objects and points too
  const json api = to_api_json(*got);
  EXPECT_EQ(api["map_uid"], "maze-1");
  EXPECT_EQ(api["frontend_ms"], 1.5);
  // Scalars landed in their columns.
  db.read([&](Connection& c) {
    Statement st(c, "SELECT frontend, backend, success, jerk_integral, map_kind FROM trials");
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.text(0), "jps");
    EXPECT_EQ(st.text(1), "gcopter");
    EXPECT_EQ(st.int64(2), 1);
    EXPECT_DOUBLE_EQ(st.real(3), 2.0);
    EXPECT_EQ(st.text(4), "maze");
  });
}

TEST(TrialRepository, FiltersPagesAndVersions) {
  TempDir dir;
  Database db(dir.file("a.db"));
  ExperimentRow e;
  e.name = "t";
  db.write([&](Connection& c) {
    insert_experiment(c, e);
    int p = 0;
    for (const char* fe : {"jps", "rrtstar"})
      for (const char* be : {"gcopter", "altro"})
        insert_trial(c, e.id, std::nullopt, std::nullopt,
                     sample_record("m", p++, fe, be, std::string(be) == "gcopter"));
  });
  db.read([&](Connection& c) {
    TrialFilter all;
    EXPECT_EQ(count_trials_matching(c, e.id, all), 4);
    TrialFilter jps;
    jps.frontend = "jps";
    EXPECT_EQ(count_trials_matching(c, e.id, jps), 2);
    TrialFilter ok;
    ok.success = true;
    EXPECT_EQ(list_trials(c, e.id, ok).size(), 2u);
    TrialFilter page;
    page.limit = 1;
    page.offset = 1;
    auto one = list_trials(c, e.id, page);
    ASSERT_EQ(one.size(), 1u);
    TrialFilter after;
    after.after = one[0].id;
    EXPECT_EQ(list_trials(c, e.id, after).size(), 2u);
  });
  auto before = db.read([&](Connection& c) { return results_version(c); });
  auto mine = db.read([&](Connection& c) { return experiment_results_version(c, e.id); });
  ExperimentRow other;
  other.name = "other";
  db.write([&](Connection& c) {
    insert_experiment(c, other);
    insert_trial(c, other.id, std::nullopt, std::nullopt,
                 sample_record("m", 0, "jps", "altro", true));
  });
  // A trial of another experiment leaves this experiment's version alone.
  EXPECT_EQ(db.read([&](Connection& c) { return experiment_results_version(c, e.id); }), mine);
  db.write([&](Connection& c) {
    insert_trial(c, e.id, std::nullopt, std::nullopt, sample_record("m", 9, "jps", "altro", false));
  });
  EXPECT_NE(db.read([&](Connection& c) { return results_version(c); }), before);
  EXPECT_NE(db.read([&](Connection& c) { return experiment_results_version(c, e.id); }), mine);
}

TEST(TrajectoryRepository, CompressedRoundTrip) {
  TempDir dir;
  Database db(dir.file("a.db"));
  ExperimentRow e;
  e.name = "t";
  json artifacts = {{"frontend_path", {{0, 0, 0}, {1, 2, 3}}},
                    {"trajectory", json::array()},
                    {"flown", {{0.0, 1.0, 2.0, 3.0}}}};
  for (int i = 0; i < 500; ++i) artifacts["trajectory"].push_back({i * 0.1, 1.0, 2.0, 3.0});
  auto id = db.write([&](Connection& c) {
    insert_experiment(c, e);
    auto t =
        insert_trial(c, e.id, std::nullopt, std::nullopt, sample_record("m", 0, "jps", "g", true));
    put_trajectory(c, *t, artifacts);
    return *t;
  });
  EXPECT_EQ(db.read([&](Connection& c) { return get_trajectory(c, id); }), artifacts);
  EXPECT_FALSE(db.read([&](Connection& c) { return get_trajectory(c, id + 1); }));
  // Deleting the experiment takes its trials and trajectories with it (foreign keys).
  db.write([&](Connection& c) { delete_experiment(c, e.id); });
  EXPECT_FALSE(db.read([&](Connection& c) { return get_trajectory(c, id); }));
}

}  // namespace
}  // namespace mpb::db

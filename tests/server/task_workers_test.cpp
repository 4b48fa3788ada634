// Tasks fail alone (issue 14): every task runs in a task worker process of the server's, so a
// task that crashes, runs away or is cancelled ends that process only. Real `mpbench serve`,
// real worker processes, states waited for (deadlines only catch real stalls).
#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/core/limits.hpp"
#include "mpbench/db/sqlite.hpp"
#include "sanitizer_build.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::process_ended;
using testing_support::ServerProcess;
using testing_support::TempDir;

// One RRT* task that runs (far) longer than any test: the largest wall-clock budget a spec may
// ask for (10 minutes; RRT* uses all of it, its path-length objective is never "good enough").
json endless_spec(const std::string& name) {
  json spec = testing_support::small_spec(name, 1, 1);
  spec["frontends"] = {"rrtstar"};
  spec.erase("budget_iters");
  spec["budget_ms"] = AdmissionLimits{}.max_budget_ms;
  return spec;
}

int64_t submit_experiment(httplib::Client& c, const json& spec) {
  auto r = c.Post("/api/experiments", spec.dump(), "application/json");
  if (!r || r->status != 202) throw std::runtime_error("submit failed: " + (r ? r->body : ""));
  return json::parse(r->body)["id"];
}

// Waits until the server's one worker process (not `other_than`) runs a task -- past its map
// and planning, when `planning` -- and returns that process's pid.
pid_t wait_worker(ServerProcess& server, httplib::Client& c, bool planning, pid_t other_than = 0) {
  const char* counter = planning ? "planning_workers" : "busy_workers";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline) {
    const json h = testing_support::body_json(c.Get("/api/health"));
    const auto kids = server.children();
    if (h[counter] == 1 && kids.size() == 1 && kids[0] != other_than) return kids[0];
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}
pid_t wait_busy_worker(ServerProcess& server, httplib::Client& c) {
  return wait_worker(server, c, false);
}

// The leases of the experiment's one running task (the DB counts a lease as an attempt).
int64_t running_task_attempts(const std::string& db_path) {
  db::Connection db(db_path);
  db::Statement st(db, "SELECT attempts FROM trial_tasks WHERE state = 'running'");
  return st.step() ? st.int64(0) : -1;
}

TEST(TaskWorkers, CancelStopsTheRunningTaskAndTheNextExperimentRuns) {
  TempDir dir;
  ServerProcess server(dir.file("c.db"), {"--task-stage-cpu-s", "0"}, 1);
  auto c = server.client();
  const int64_t endless = submit_experiment(c, endless_spec("endless"));
  // Planning, not only busy: a cancel that lands after the lease but before the task is handed
  // to the process only withholds the task, and the idle process rightly lives on (a CI failure
  // under load: "the worker kept its cancelled task").
  const pid_t worker = wait_worker(server, c, true);
  ASSERT_GT(worker, 0);
  auto r = c.Post(("/api/experiments/" + std::to_string(endless) + "/cancel").c_str(), "",
                  "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_TRUE(process_ended(worker)) << "the worker kept its cancelled task";
  const int64_t next = submit_experiment(c, testing_support::small_spec("next", 1, 1));
  EXPECT_EQ(testing_support::wait_final(c, next)["status"], "done");
  EXPECT_EQ(testing_support::body_json(
                c.Get(("/api/experiments/" + std::to_string(endless)).c_str()))["status"],
            "cancelled");
}

TEST(TaskWorkers, ATaskPastItsCpuLimitFailsAloneAndTheOthersFinish) {
  TempDir dir;
  // Nice 0: on a loaded machine a niced worker would take minutes for its 2 CPU seconds.
  ServerProcess server(dir.file("cpu.db"), {"--task-stage-cpu-s", "1", "--task-nice", "0"}, 1);
  auto c = server.client();
  json spec = testing_support::small_spec("cpu", 1, 1);
  spec["frontends"] = {"jps", "rrtstar"};  // jps: done in milliseconds; rrtstar: endless
  spec["budget_iters"] = 1000000000;
  const int64_t id = submit_experiment(c, spec);
  const json e = testing_support::wait_final(c, id, 300);
  ASSERT_EQ(e["status"], "failed") << e.dump();
  const std::string error = e["error"];
  EXPECT_NE(error.find("1 of 2 tasks failed"), std::string::npos) << error;
  EXPECT_NE(error.find("rrtstar"), std::string::npos) << error;
  EXPECT_NE(error.find("CPU time limit of 2 s"), std::string::npos) << error;
  const auto trials = testing_support::all_trials(c, id);
  ASSERT_EQ(trials.size(), 1u);  // jps's trial is stored
  EXPECT_EQ(trials[0]["frontend"], "jps");
  // Failed at once: CPU time is not a matter of load, so the task was not run again.
  db::Connection db(dir.file("cpu.db"));
  db::Statement st(db, "SELECT attempts FROM trial_tasks WHERE state = 'failed'");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.int64(0), 1);
}

// A kill is a task's death only once the worker plans: one during the map's preparation counts
// against the map (and twice gives the map up, so its trial fails at stage "map" at once). The
// worker says when it plans (health's planning_workers), so every kill here lands in the trial.
TEST(TaskWorkers, ATaskThatKillsItsWorkerIsFailedAfterItsAttempts) {
  // As a bug in a planner would. A sanitizer's runtime catches SIGSEGV itself and exits with its
  // own status (TSan: 66, "SEGV on unknown address", the address being the sender's pid), so
  // under one the worker dies of SIGKILL instead, which no handler can turn into an exit.
  const int crash = testing_support::kSanitized ? SIGKILL : SIGSEGV;
  TempDir dir;
  ServerProcess server(dir.file("a.db"), {"--task-attempts", "2", "--task-stage-cpu-s", "0"}, 1);
  auto c = server.client();
  const int64_t id = submit_experiment(c, endless_spec("crashy"));
  pid_t last = 0;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const pid_t worker = wait_worker(server, c, true, last);
    ASSERT_GT(worker, 0) << "attempt " << attempt;
    ASSERT_EQ(running_task_attempts(dir.file("a.db")), attempt);
    ::kill(worker, crash);
    ASSERT_TRUE(process_ended(worker));
    last = worker;
  }
  const json e = testing_support::wait_final(c, id);
  ASSERT_EQ(e["status"], "failed") << e.dump();
  const std::string error = e["error"];
  EXPECT_NE(error.find(crash == SIGSEGV ? "SIGSEGV" : "SIGKILL"), std::string::npos) << error;
  EXPECT_NE(error.find("attempt 2 of 2"), std::string::npos) << error;
  EXPECT_LT(server.rss_mb(), 300);
  // The server goes on: the next experiment runs.
  const int64_t next = submit_experiment(c, testing_support::small_spec("after", 1, 1));
  EXPECT_EQ(testing_support::wait_final(c, next)["status"], "done");
}

TEST(TaskWorkers, AMapThatCrashesItsWorkersFailsItsTrialsNotTheServer) {
  TempDir dir;
  ServerProcess server(dir.file("p.db"), {}, 1);
  auto c = server.client();
  // Issue 14 item 2: this radius wrapped the ECS grid to zero cells and segfaulted the server on
  // every restart. Refusing it (422) or failing its trials are both fine; the server must live.
  const json spec = json::parse(R"({"name":"radius_wrap","maps":[{"kind":"maze","count":1,
      "params":{"size_x":20,"size_y":20,"size_z":40}}],"frontends":["jps"],"backends":["gcopter"],
      "robot":{"radius":9.5367431640625e-06},"budget_iters":100,"simulate":false})");
  auto r = c.Post("/api/experiments", spec.dump(), "application/json");
  ASSERT_TRUE(r);
  if (r->status == 202) {
    const int64_t id = json::parse(r->body)["id"];
    const json e = testing_support::wait_final(c, id, 300);
    EXPECT_TRUE(e["status"] == "done" || e["status"] == "failed") << e.dump();
    for (const auto& t : testing_support::all_trials(c, id)) {
      EXPECT_EQ(t["failure_stage"], "map");
      EXPECT_FALSE(t["failure_reason"].get<std::string>().empty());
    }
  } else {
    EXPECT_EQ(r->status, 422) << r->body;
  }
  EXPECT_TRUE(server.alive());
  EXPECT_LT(server.rss_mb(), 300);
  const int64_t next = submit_experiment(c, testing_support::small_spec("after", 1, 1));
  EXPECT_EQ(testing_support::wait_final(c, next)["status"], "done");
}

TEST(TaskWorkers, SigtermStopsAServerWithATaskAndARequestInFlight) {
  TempDir dir;
  const std::string db = dir.file("t.db");
  ServerProcess server(db, {"--task-stage-cpu-s", "0", "--body-timeout-s", "3600"}, 1);
  auto c = server.client();
  submit_experiment(c, endless_spec("endless"));
  const pid_t worker = wait_busy_worker(server, c);
  ASSERT_GT(worker, 0);
  // A request whose body never comes: its thread waits in a read.
  testing_support::RawSocket stuck(server.port());
  ASSERT_TRUE(
      stuck.send("POST /api/maps/upload?format=xyz HTTP/1.1\r\nHost: x\r\n"
                 "Content-Length: 1000000\r\n\r\n0 0 0\n"));
  ASSERT_EQ(testing_support::body_json(c.Get("/api/health"))["status"], "ok");
  ::kill(server.pid(), SIGTERM);
  EXPECT_EQ(server.wait_exit(120), 0);
  EXPECT_TRUE(process_ended(worker));
  // The task killed by the stop is queued again, its attempt not counted.
  db::Connection check(db);
  db::Statement st(check, "SELECT state, attempts FROM trial_tasks");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.text(0), "queued");
  EXPECT_EQ(st.int64(1), 0);
}

}  // namespace
}  // namespace mpb

// /api/health's queue counts and busy workers come from one snapshot (issue 14): sampled all
// through a running experiment, a leased task is never counted as queued, the running tasks are
// exactly the busy workers, and queued + running only falls. Real `mpbench serve` with two task
// workers; the experiment's end is a state waited for.
#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

TEST(HealthCounts, QueueCountsAddUpWithTheBusyWorkersAtEverySample) {
  TempDir dir;
  ServerProcess server(dir.file("h.db"), {}, 2);
  auto c = server.client();
  // 12 tasks; RRT* uses its whole 150 ms budget, so workers are seen busy between samples.
  json spec = testing_support::small_spec("health", 6, 1);
  spec["frontends"] = {"jps", "rrtstar"};
  spec.erase("budget_iters");
  spec["budget_ms"] = 150;
  spec["simulate"] = false;
  const int64_t total = 12;
  auto r = c.Post("/api/experiments", spec.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string path = "/api/experiments/" + json::parse(r->body)["id"].dump();

  int samples = 0, busy_samples = 0;
  int64_t remaining = total;  // queued + running: tasks only ever leave
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
  for (;;) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the experiment did not finish";
    const json h = testing_support::body_json(c.Get("/api/health"));
    const int64_t queued = h["queue"]["queued"], running = h["queue"]["running"];
    const int busy = h["busy_workers"], planning = h["planning_workers"];
    ++samples;
    busy_samples += busy > 0;
    ASSERT_EQ(running, busy) << h.dump();
    ASSERT_LE(planning, busy) << h.dump();
    ASSERT_LE(busy, 2) << h.dump();
    ASSERT_GE(queued, 0) << h.dump();
    ASSERT_LE(queued + running, remaining) << h.dump();
    remaining = queued + running;
    const std::string status = testing_support::body_json(c.Get(path.c_str()))["status"];
    if (status != "queued" && status != "running") {
      EXPECT_EQ(status, "done");
      if (remaining == 0) break;  // the last worker has let go of its task too
    }
  }
  EXPECT_GT(busy_samples, 0) << samples << " samples";
}

}  // namespace
}  // namespace mpb

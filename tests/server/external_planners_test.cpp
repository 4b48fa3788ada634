// The server and the operator's planners file (docs/planners.md): a real `mpbench serve
// --planners FILE` lists the file's front-end and back-end, refuses any planner name that is not
// built in or in the file (so the API never starts a command the operator did not register),
// and its task workers run an experiment on the registered external planners end to end.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "db/temp_dir.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

json declarations() {
  const std::string tests = std::string(MPBENCH_SOURCE_DIR) + "/tests";
  return {{"planners",
           {{{"name", "reference"},
             {"kind", "frontend"},
             {"command", {"python3", tests + "/frontend/external/reference_planner.py"}},
             {"iteration_timeout_ms", 30000}},
            {{"name", "reference_backend"},
             {"kind", "backend"},
             {"command", {"python3", tests + "/backend/external/reference_backend.py"}},
             {"corridor", true},
             {"timeout_ms", 30000}}}}};
}

bool lists(const json& entries, const std::string& name) {
  for (const auto& e : entries)
    if (e["name"] == name) return true;
  return false;
}

TEST(ExternalPlannersServer, OnlyThePlannersFilesPlannersAreAcceptedAndTheyRunInTheWorkers) {
  TempDir dir;
  std::ofstream(dir.file("planners.json")) << declarations();
  ServerProcess server(dir.file("lab.db"), {"--planners", dir.file("planners.json")}, 1);
  auto c = server.client();
  const json planners = testing_support::body_json(c.Get("/api/planners"));
  EXPECT_TRUE(lists(planners["frontends"], "reference"));
  EXPECT_TRUE(lists(planners["backends"], "reference_backend"));
  EXPECT_TRUE(lists(planners["backends"], "gcopter"));

  auto post = [&](const json& spec) {
    auto r = c.Post("/api/experiments", spec.dump(), "application/json");
    EXPECT_TRUE(r);
    return r;
  };
  // Names the file does not hold are refused like any unknown planner, front-end or back-end;
  // a spec has no way to name a command.
  json spec = testing_support::small_spec("refused", 1, 1);
  spec["frontends"] = {"not_registered"};
  auto refused = post(spec);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422) << refused->body;
  EXPECT_NE(refused->body.find("not_registered"), std::string::npos) << refused->body;
  spec = testing_support::small_spec("refused", 1, 1, {"not_registered_backend"});
  refused = post(spec);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422) << refused->body;
  EXPECT_NE(refused->body.find("not_registered_backend"), std::string::npos) << refused->body;
  spec = testing_support::small_spec("refused", 1, 1);
  spec["frontends"] = {"reference_backend"};  // a back-end is not a front-end
  refused = post(spec);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422) << refused->body;
  spec = testing_support::small_spec("refused", 1, 1);
  spec["frontends"] = {"python3"};
  spec["frontend_params"] = {{"python3", {{"command", {"/bin/sh"}}}}};
  refused = post(spec);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422) << refused->body;

  // The registered ones run in the server's task workers (which load the same file).
  spec = testing_support::small_spec("external", 1, 2, {"reference_backend", "gcopter"});
  spec["frontends"] = {"reference", "jps"};
  spec["simulate"] = false;
  auto accepted = post(spec);
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->status, 202) << accepted->body;
  const int64_t id = json::parse(accepted->body)["id"];
  const json done = testing_support::wait_final(c, id, 600);
  ASSERT_EQ(done["status"], "done") << done.dump();
  const auto trials = testing_support::all_trials(c, id);
  EXPECT_EQ(trials.size(), 2u * 2u * 2u);  // problems x front-ends x back-ends
  int external_backend_runs = 0;
  for (const auto& t : trials) {
    const bool external_front = t["frontend"] == "reference";
    const bool external_back = t["backend"] == "reference_backend";
    EXPECT_EQ(t["frontend_roundtrip_ms"].is_number(), external_front) << t.dump();
    if (t["backend_success"].is_null()) continue;  // the front-end found no path
    EXPECT_EQ(t["backend_roundtrip_ms"].is_number(), external_back) << t.dump();
    if (!external_back) continue;
    ++external_backend_runs;
    EXPECT_EQ(t["backend_success"], true) << t.dump();
    EXPECT_EQ(t["backend_ms"], 0.25) << "the back-end's own report";
  }
  EXPECT_GT(external_backend_runs, 0);
}

}  // namespace
}  // namespace mpb

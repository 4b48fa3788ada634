// External front-ends over the planner protocol (docs/planners.md), against the reference
// planner tests/frontend/external/reference_planner.py: it checks every message mpbench sends and
// misbehaves on request (mode parameter), so each failure reason is produced by a real process.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/frontend/external.hpp"
#include "mpbench/frontend/registry.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

json reference_declaration() {
  return {{"name", "reference"},
          {"kind", "frontend"},
          {"command",
           {"python3",
            std::string(MPBENCH_SOURCE_DIR) + "/tests/frontend/external/reference_planner.py"}},
          {"grace_ms", 3000},  // generous: a loaded machine must not turn "ok" into a timeout
          {"iteration_timeout_ms", 2000},
          {"params",
           {{{"name", "mode"},
             {"choices", {"ok", "crash", "hang", "garbage", "through", "wrong_id"}},
             {"default", "ok"},
             {"help", "how the reference planner answers"}}}}};
}

// Registered once per test process (a planners file is loaded once, at start).
void register_reference() {
  static const bool loaded = [] {
    static testing_support::TempDir dir;
    std::ofstream(dir.file("planners.json")) << json{{"planners", {reference_declaration()}}};
    auto status = load_planners_file(dir.file("planners.json"));
    EXPECT_TRUE(status.ok()) << (status.ok() ? "" : status.error().message);
    return status.ok();
  }();
  ASSERT_TRUE(loaded);
}

VoxelMap empty_map(double size_x = 4.0) {
  return VoxelMap::covering(Eigen::Vector3d::Zero(), Eigen::Vector3d(size_x, 2.0, 1.0), 0.1);
}

// A wall across x = 2 m with nothing around it: the straight line from x = 1 to x = 3 crosses it.
VoxelMap walled_map() {
  VoxelMap map = empty_map();
  for (int y = 0; y < map.dims().y(); ++y)
    for (int z = 0; z < map.dims().z(); ++z) map.set_occupied(Eigen::Vector3i(20, y, z));
  return map;
}

FrontEndResult plan(const VoxelMap& map, const std::string& mode, double budget_ms = 200) {
  auto planner = make_frontend("reference", {{"mode", mode}});
  EXPECT_TRUE(planner.ok()) << planner.error().message;
  FrontEndRequest req;
  req.map = &map;
  req.problem.start = Eigen::Vector3d(1.05, 1.05, 0.55);
  req.problem.goal = Eigen::Vector3d(3.05, 1.05, 0.55);
  req.budget.time_ms = budget_ms;
  req.seed = 4;
  return (*planner)->plan(req);
}

TEST(ExternalPlanner, TheReferencePlannerAcceptsEveryMessageAndTheMapIsSentOncePerMap) {
  register_reference();
  const VoxelMap a = empty_map(), b = empty_map(5.0);
  FrontEndResult first = plan(a, "ok");
  ASSERT_TRUE(first.success()) << to_string(first.status) << ": " << first.reason;
  EXPECT_EQ(first.path.size(), 2u);
  EXPECT_NEAR(first.length_m, 2.0, 1e-9);
  EXPECT_EQ(first.time_ms, 0.5);  // the planner's own report
  ASSERT_TRUE(first.roundtrip_ms.has_value());
  EXPECT_GT(*first.roundtrip_ms, 0.0);
  EXPECT_EQ(first.expansions, 1);  // maps received by this process so far
  EXPECT_EQ(plan(a, "ok").expansions, 1);
  EXPECT_EQ(plan(b, "ok").expansions, 2);
  EXPECT_EQ(plan(a, "ok").expansions, 3);
}

TEST(ExternalPlanner, EachMisbehaviourHasItsReasonAndTheNextProblemRuns) {
  register_reference();
  const VoxelMap map = empty_map();
  struct Case {
    const char* mode;
    FrontEndStatus status;
    const char* reason;
  };
  for (const Case& c : {Case{"crash", FrontEndStatus::crash, "exited with status 3"},
                        Case{"hang", FrontEndStatus::timeout, "was killed"},
                        Case{"garbage", FrontEndStatus::protocol_error, "not JSON"},
                        Case{"wrong_id", FrontEndStatus::protocol_error, "answers request"}}) {
    const FrontEndResult bad = plan(map, c.mode, 50);
    EXPECT_EQ(bad.status, c.status) << c.mode << ": " << bad.reason;
    EXPECT_NE(bad.reason.find(c.reason), std::string::npos) << c.mode << ": " << bad.reason;
    // A fresh process answers the next problem (it received the map again: expansions 1).
    const FrontEndResult next = plan(map, "ok");
    EXPECT_TRUE(next.success()) << "after " << c.mode << ": " << next.reason;
    EXPECT_EQ(next.expansions, 1) << "after " << c.mode;
  }
}

TEST(ExternalPlanner, APathThroughAnObstacleIsAnInvalidPath) {
  register_reference();
  const VoxelMap map = walled_map();
  const FrontEndResult r = plan(map, "through");
  EXPECT_EQ(r.status, FrontEndStatus::invalid_path);
  EXPECT_NE(r.reason.find("crosses an obstacle"), std::string::npos) << r.reason;
  // The process is sound: it keeps its map and answers the next problem.
  const VoxelMap open = empty_map();
  EXPECT_TRUE(plan(open, "ok").success());
}

TEST(ExternalPlanner, RegisteredNamesAndParametersReachSpecsAndRefusals) {
  register_reference();
  const auto known = known_frontend_names();
  EXPECT_NE(std::find(known.begin(), known.end(), "reference"), known.end());
  auto params = frontend_params("reference");
  ASSERT_TRUE(params.ok());
  ASSERT_EQ(params->size(), 1u);
  EXPECT_EQ(params->front().choices.size(), 6u);
  auto bad = make_frontend("reference", {{"mode", "explode"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("mode"), std::string::npos);
  EXPECT_FALSE(make_frontend("unregistered_planner").ok());
  // Loaded once: a second file is refused, so a running server's set never changes.
  testing_support::TempDir dir;
  std::ofstream(dir.file("more.json")) << json{{"planners", json::array()}};
  EXPECT_FALSE(load_planners_file(dir.file("more.json")).ok());
}

TEST(ExternalPlanner, PlannersFilesAreCheckedKeyByKey) {
  auto refused = [](json planner, const std::string& words) {
    auto r = parse_planners(json{{"planners", {std::move(planner)}}}, "/tmp");
    ASSERT_FALSE(r.ok()) << "accepted: " << words;
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  };
  json ok = reference_declaration();
  ASSERT_TRUE(parse_planners(json{{"planners", {ok}}}, "/tmp").ok());
  EXPECT_EQ(parse_planners(json{{"planners", {ok}}}, "/base")->front().directory, "/base");
  json j = ok;
  j["kind"] = "backend";  // a back-end has no budget to add grace to (back-ends: timeout_ms)
  refused(j, "'grace_ms' is for front-ends");
  j = ok;
  j["name"] = "Bad Name";
  refused(j, "'name'");
  j = ok;
  j["command"] = json::array();
  refused(j, "'command'");
  j = ok;
  j["grace_ms"] = -1;
  refused(j, "'grace_ms'");
  j = ok;
  j["colour"] = "red";
  refused(j, "unknown key 'colour'");
  j = ok;
  j["params"] = {{{"name", "w"}, {"default", 9}, {"min", 1}, {"max", 5}}};
  refused(j, "min <= default <= max");
  auto twice = parse_planners(json{{"planners", {ok, ok}}}, "/tmp");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message.find("twice"), std::string::npos);
  EXPECT_FALSE(parse_planners(json::array(), "/tmp").ok());
}

}  // namespace
}  // namespace mpb

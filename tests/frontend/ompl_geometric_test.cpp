// Every "ompl:" planner plans on a default map (the paper's 20 x 10 x 5 m obstacle map at 0.1 m,
// inflated by 0.3 m) through the registry; its parameters are OMPL's own declarations.
#include <algorithm>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "mpbench/frontend/ompl_geometric.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

struct DefaultScenario {
  VoxelMap map;
  Problem problem;
};

DefaultScenario default_map(const char* kind) {
  auto env = generate_environment(kind, nlohmann::json::object(), 3);
  EXPECT_TRUE(env.ok()) << (env.ok() ? "" : env.error().message);
  DefaultScenario out{env->rasterize(0.1).inflated(0.3), {}};
  auto problems = sample_problems(out.map, env->record, 1, 3, 14.0);
  EXPECT_FALSE(problems.empty());
  if (!problems.empty()) out.problem = problems.front();
  return out;
}

const DefaultScenario& default_obstacle_map() {
  static const DefaultScenario s = default_map("obstacle");
  return s;
}

const DefaultScenario& default_maze_map() {
  static const DefaultScenario s = default_map("maze");
  return s;
}

FrontEndRequest ompl_request(const DefaultScenario& s, int64_t units, uint64_t seed) {
  FrontEndRequest req;
  req.map = &s.map;
  req.problem = s.problem;
  req.budget.iterations = units;
  req.seed = seed;
  return req;
}

// A path found on `s` starts at the start, ends in the goal ball and every segment is free.
void expect_valid_path(const DefaultScenario& s, const FrontEndRequest& req,
                       const FrontEndResult& r) {
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_LE((r.path.front() - s.problem.start).norm(), 1e-9);
  EXPECT_LE((r.path.back() - s.problem.goal).norm(), req.goal_threshold + 1e-9);
  for (size_t k = 1; k < r.path.size(); ++k)
    ASSERT_TRUE(s.map.segment_free(r.path[k - 1], r.path[k])) << "segment " << k << " collides";
  EXPECT_NEAR(r.length_m, path_length(r.path), 1e-6);
  EXPECT_GE(r.length_m, (s.problem.goal - s.problem.start).norm() - req.goal_threshold - 1e-9);
}

const ParamSpec* find(const ParamSpecs& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}

TEST(OmplGeometric, NamesAreKnownToTheRegistryAndSpecs) {
  const auto known = known_frontend_names();
  for (const char* name : {"ompl:RRTConnect", "ompl:PRMstar", "ompl:KPIECE1"}) {
    EXPECT_NE(std::find(known.begin(), known.end(), name), known.end()) << name;
    EXPECT_TRUE(frontend_params(name).ok()) << name;
  }
  EXPECT_FALSE(make_frontend("ompl:NoSuchPlanner").ok());
  // The planners the issue names, offered now that their work is bounded.
  for (const char* name : {"ompl:InformedRRTstar", "ompl:BITstar", "ompl:LazyPRMstar", "ompl:FMT"})
    EXPECT_NE(std::find(known.begin(), known.end(), name), known.end()) << name;
  // Planners that need more than a voxel map, or several threads per trial, are not offered.
  // Planners that need more than a voxel map or several threads per trial, or that OMPL 1.5
  // does not let us make reproducible (SPARS, SPARStwo, STRIDE), are not offered.
  for (const char* name : {"ompl:pRRT", "ompl:CForest", "ompl:LazyLBTRRT", "ompl:XXL", "ompl:SPARS",
                           "ompl:SPARStwo", "ompl:STRIDE"})
    EXPECT_FALSE(make_frontend(name).ok()) << name;
  // The built-in list (demo, bench) is unchanged: OMPL's planners are opt-in by name.
  const auto builtin = frontend_names();
  EXPECT_EQ(std::count_if(builtin.begin(), builtin.end(),
                          [](const std::string& n) { return n.rfind("ompl:", 0) == 0; }),
            0);
}

TEST(OmplGeometric, ParametersAreOmplsDeclarations) {
  // RRTConnect declares range "0.:1.:10000." with 0 (= OMPL picks it) as the default.
  auto rrtc = frontend_params("ompl:RRTConnect");
  ASSERT_TRUE(rrtc.ok());
  const ParamSpec* range = find(*rrtc, "range");
  ASSERT_TRUE(range);
  EXPECT_EQ(range->default_value, 0.0);
  EXPECT_EQ(range->min, 0.0);
  EXPECT_EQ(range->max, 10000.0);
  EXPECT_FALSE(range->integer);
  // PRM: an integer neighbour count, its default inside the range OMPL declares.
  auto prm = frontend_params("ompl:PRM");
  ASSERT_TRUE(prm.ok());
  const ParamSpec* neighbours = find(*prm, "max_nearest_neighbors");
  ASSERT_TRUE(neighbours);
  EXPECT_TRUE(neighbours->integer);
  EXPECT_LE(neighbours->min, neighbours->default_value);
  EXPECT_LE(neighbours->default_value, neighbours->max);
  // Bad values are refused with the name and range, as for built-in planners.
  auto bad = make_frontend("ompl:RRTConnect", {{"range", -1.0}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("range"), std::string::npos);
  EXPECT_FALSE(make_frontend("ompl:RRTConnect", {{"rewire_factor", 1.2}}).ok());
}

TEST(OmplGeometric, AGivenRangeReachesThePlanner) {
  // RRT with range 0.5 m adds motions no longer than 0.5 m, so every path edge is that short
  // (the last leg to the goal point is ours and may be up to the goal threshold long).
  const auto& s = default_obstacle_map();
  auto planner = make_frontend("ompl:RRT", {{"range", 0.5}});
  ASSERT_TRUE(planner.ok());
  FrontEndRequest req;
  req.map = &s.map;
  req.problem = s.problem;
  req.budget.iterations = 400000;
  req.seed = 5;
  const FrontEndResult r = (*planner)->plan(req);
  ASSERT_TRUE(r.success()) << to_string(r.status) << " " << r.reason;
  for (size_t k = 1; k + 1 < r.path.size(); ++k)
    EXPECT_LE((r.path[k] - r.path[k - 1]).norm(), 0.5 + 1e-9) << k;
}

class OmplGeometricPlans : public testing::TestWithParam<std::string> {};

// The work units (state draws, state and motion checks, informed draws, heuristic evaluations)
// a planner may spend beyond its budget: it checks the termination condition between steps, and
// one step (an RRT extension, a batch of BIT* samples, a LazyPRM path check) costs at most this.
// BIT*'s step after a batch rebuilds its queue, a heuristic per vertex, so its step grows with
// the graph: the bound allows 2 % of the budget on top.
int64_t work_bound(int64_t units) {
  return units + 10000 + units / 50;
}

// The budget a planner gets on the default maps. The informed tree searches evaluate a heuristic
// per queue operation, and every evaluation is a unit, so their units are cheap: 30,000 are
// 2-4 ms of CPU for BIT* and AIT*, about 60 ms for RRT*; they get more of them.
// OMPL's geometric SST, which extends by random motions, needs more of them on the maze;
// LBTRRT's CPU per unit grows with its tree (its dynamic shortest paths), so it gets fewer.
// The maze gets twice the budget.
int64_t units_for(const std::string& name) {
  for (const char* informed : {"ompl:BITstar", "ompl:ABITstar", "ompl:AITstar"})
    if (name == informed) return 1000000;
  if (name == "ompl:SST") return 100000;
  if (name == "ompl:LBTRRT") return 10000;
  return 30000;
}

// Offered, bounded, seeded, and still not reproducible bit for bit: two plans with the same seed
// in one process diverge after a few thousand units. Every RNG they own is seeded; what is left
// is inside OMPL (docs/planners.md), and the test reports them as skipped, not passed.
bool reproducible(const std::string& name) {
  for (const char* other : {"ompl:BITstar", "ompl:ABITstar", "ompl:LBTRRT"})
    if (name == other) return false;
  return true;
}

TEST_P(OmplGeometricPlans, CollisionFreePathOnTheDefaultObstacleMap) {
  const auto& s = default_obstacle_map();
  auto planner = make_frontend(GetParam());
  ASSERT_TRUE(planner.ok()) << planner.error().message;
  const FrontEndRequest req = ompl_request(s, units_for(GetParam()), 9);
  const FrontEndResult r = (*planner)->plan(req);
  ASSERT_TRUE(r.success()) << GetParam() << ": " << to_string(r.status) << " " << r.reason;
  expect_valid_path(s, req, r);
  EXPECT_GT(r.expansions, 0);
  EXPECT_LE(r.expansions, work_bound(req.budget.iterations.value()));
}

TEST_P(OmplGeometricPlans, CollisionFreePathOnTheDefaultMaze) {
  const auto& s = default_maze_map();
  auto planner = make_frontend(GetParam());
  ASSERT_TRUE(planner.ok()) << planner.error().message;
  const FrontEndRequest req = ompl_request(s, 2 * units_for(GetParam()), 10);
  const FrontEndResult r = (*planner)->plan(req);
  ASSERT_TRUE(r.success()) << GetParam() << ": " << to_string(r.status) << " " << r.reason;
  expect_valid_path(s, req, r);
  EXPECT_LE(r.expansions, work_bound(req.budget.iterations.value()));
}

TEST_P(OmplGeometricPlans, IterationBudgetBoundsTheWork) {
  // Whatever the budget, a plan ends within one step of it, solved or not: the work, not the
  // clock, is what the iteration budget bounds. A budget too small to solve still returns.
  const auto& s = default_obstacle_map();
  auto planner = make_frontend(GetParam());
  ASSERT_TRUE(planner.ok()) << planner.error().message;
  for (const int64_t units : {200, 5000}) {
    const FrontEndRequest req = ompl_request(s, units, 11);
    const FrontEndResult r = (*planner)->plan(req);
    EXPECT_GE(r.expansions, std::min<int64_t>(units, 1)) << units;
    EXPECT_LE(r.expansions, work_bound(units)) << units;
    if (r.success())
      expect_valid_path(s, req, r);
    else
      EXPECT_EQ(r.status, FrontEndStatus::timeout) << units << " " << r.reason;
  }
}

TEST_P(OmplGeometricPlans, SameSeedSamePathOtherSeedOtherPath) {
  if (!reproducible(GetParam())) GTEST_SKIP() << GetParam() << " is not reproducible in OMPL 1.5";
  const auto& s = default_obstacle_map();
  auto planner = make_frontend(GetParam());
  ASSERT_TRUE(planner.ok()) << planner.error().message;
  const int64_t units = units_for(GetParam()) * 2 / 3;
  const FrontEndResult a = (*planner)->plan(ompl_request(s, units, 21));
  const FrontEndResult b = (*planner)->plan(ompl_request(s, units, 21));
  const FrontEndResult c = (*planner)->plan(ompl_request(s, units, 22));
  ASSERT_TRUE(a.success()) << to_string(a.status) << " " << a.reason;
  ASSERT_TRUE(c.success()) << to_string(c.status) << " " << c.reason;
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.expansions, b.expansions);
  EXPECT_EQ(a.path, b.path);  // bit for bit
  EXPECT_NE(a.path, c.path);
}

TEST(OmplGeometric, TwoThreadsAtOncePlanWhatOneThreadPlans) {
  // Plans share nothing mutable: each builds its own space, samplers, goal and planner, so two
  // plans running at once give the paths they give one after the other.
  const auto& s = default_obstacle_map();
  for (const char* name : {"ompl:PRM", "ompl:KPIECE1", "ompl:InformedRRTstar", "ompl:FMT"}) {
    auto planner = make_frontend(name);
    ASSERT_TRUE(planner.ok()) << name;
    const FrontEndResult alone = (*planner)->plan(ompl_request(s, 20000, 31));
    ASSERT_TRUE(alone.success()) << name << ": " << alone.reason;
    FrontEndResult a, b;
    std::thread ta([&] { a = (*planner)->plan(ompl_request(s, 20000, 31)); });
    std::thread tb([&] { b = (*planner)->plan(ompl_request(s, 20000, 31)); });
    ta.join();
    tb.join();
    EXPECT_EQ(a.path, alone.path) << name;
    EXPECT_EQ(b.path, alone.path) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(All, OmplGeometricPlans, testing::ValuesIn(ompl_geometric_names()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param.substr(kOmplPrefix.size());
                         });

}  // namespace
}  // namespace mpb

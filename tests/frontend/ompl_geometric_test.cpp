// Every "ompl:" planner plans on a default map (the paper's 20 x 10 x 5 m obstacle map at 0.1 m,
// inflated by 0.3 m) through the registry; its parameters are OMPL's own declarations.
#include <algorithm>
#include <string>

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

const DefaultScenario& default_obstacle_map() {
  static const DefaultScenario s = [] {
    auto env = generate_environment("obstacle", nlohmann::json::object(), 3);
    EXPECT_TRUE(env.ok()) << (env.ok() ? "" : env.error().message);
    DefaultScenario out{env->rasterize(0.1).inflated(0.3), {}};
    auto problems = sample_problems(out.map, env->record, 1, 3, 14.0);
    EXPECT_FALSE(problems.empty());
    if (!problems.empty()) out.problem = problems.front();
    return out;
  }();
  return s;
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
  // Planners whose work an iteration budget does not bound (or that found no path on the
  // default map) are not offered: a trial must never hold a worker thread unbounded.
  for (const char* name : {"ompl:BITstar", "ompl:LazyPRM", "ompl:SPARStwo", "ompl:BFMT", "ompl:FMT",
                           "ompl:SPARS", "ompl:InformedRRTstar"})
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

TEST_P(OmplGeometricPlans, CollisionFreePathOnTheDefaultObstacleMap) {
  const auto& s = default_obstacle_map();
  auto planner = make_frontend(GetParam());
  ASSERT_TRUE(planner.ok()) << planner.error().message;
  FrontEndRequest req;
  req.map = &s.map;
  req.problem = s.problem;
  req.budget.iterations = 30000;  // collision checks
  req.seed = 9;
  const FrontEndResult r = (*planner)->plan(req);
  ASSERT_TRUE(r.success()) << GetParam() << ": " << to_string(r.status) << " " << r.reason;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_LE((r.path.front() - s.problem.start).norm(), 1e-9);
  EXPECT_LE((r.path.back() - s.problem.goal).norm(), req.goal_threshold + 1e-9);
  for (size_t k = 1; k < r.path.size(); ++k)
    ASSERT_TRUE(s.map.segment_free(r.path[k - 1], r.path[k])) << "segment " << k << " collides";
  EXPECT_NEAR(r.length_m, path_length(r.path), 1e-6);
  EXPECT_GE(r.length_m, (s.problem.goal - s.problem.start).norm() - req.goal_threshold - 1e-9);
  EXPECT_GT(r.expansions, 0);
  EXPECT_LE(r.expansions, req.budget.iterations.value() + 10000);  // stops near the budget
}

INSTANTIATE_TEST_SUITE_P(All, OmplGeometricPlans, testing::ValuesIn(ompl_geometric_names()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param.substr(kOmplPrefix.size());
                         });

}  // namespace
}  // namespace mpb

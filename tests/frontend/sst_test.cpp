// SST front-end: dynamically feasible, collision-free double-integrator plans; determinism.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <utility>

#include "frontend/generated_case.hpp"
#include "mpbench/frontend/sst.hpp"

namespace mpb {
namespace {

// 8 x 4 x 3 m at 0.1 m; a 0.2 m wall across x = 4 m with a 1.4 m square window, inflated 0.3 m.
VoxelMap wall_with_window() {
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {8, 4, 3}, 0.1);
  for (int x = 39; x <= 40; ++x)
    for (int y = 0; y < map.dims().y(); ++y)
      for (int z = 0; z < map.dims().z(); ++z) {
        const bool window = y >= 13 && y < 27 && z >= 8 && z < 22;
        if (!window) map.set_occupied({x, y, z});
      }
  return map.inflated(0.3);
}

using test::generated_case;
using test::GeneratedCase;

std::unique_ptr<FrontEnd> make_sst(const nlohmann::json& params = nullptr) {
  auto values = resolve_params(SstFrontEnd::param_specs(), params, "sst");
  EXPECT_TRUE(values.ok()) << values.error().message;
  return std::make_unique<SstFrontEnd>(*values);
}

FrontEndRequest sst_request(const VoxelMap& map, Eigen::Vector3d start, Eigen::Vector3d goal,
                            int64_t iterations, uint64_t seed = 5) {
  FrontEndRequest r;
  r.map = &map;
  r.problem = {start, goal};
  r.budget.iterations = iterations;
  r.seed = seed;
  return r;
}

void expect_feasible_plan(const FrontEndRequest& request, const FrontEndResult& result,
                          double step) {
  ASSERT_TRUE(result.success()) << to_string(result.status) << ": " << result.reason;
  const auto& s = result.states;
  ASSERT_GE(s.size(), 2u);
  ASSERT_EQ(result.path.size(), s.size());
  EXPECT_EQ(s.front().p, request.problem.start);
  EXPECT_EQ(s.front().v, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.front().t, 0.0);
  EXPECT_LE((s.back().p - request.problem.goal).norm(), request.goal_threshold + 1e-9);
  EXPECT_DOUBLE_EQ(result.duration_s, s.back().t);
  const double tol = 1e-9;
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(result.path[i], s[i].p);
    EXPECT_LE(s[i].v.norm(), request.limits.v_max + tol) << "state " << i;
    EXPECT_LE(s[i].a.norm(), request.limits.a_max + tol) << "state " << i;
    if (i == 0) continue;
    const double h = s[i].t - s[i - 1].t;
    EXPECT_NEAR(h, step, 1e-9);
    // Constant acceleration over each step: the states integrate exactly to the next one.
    const TimedState& a = s[i - 1];
    EXPECT_LE((a.p + a.v * h + 0.5 * a.a * h * h - s[i].p).norm(), 1e-9) << "state " << i;
    EXPECT_LE((a.v + a.a * h - s[i].v).norm(), 1e-9) << "state " << i;
    EXPECT_TRUE(request.map->segment_free(result.path[i - 1], result.path[i])) << "segment " << i;
  }
}

TEST(Sst, PlansThroughAWindowWithinTheLimits) {
  const VoxelMap map = wall_with_window();
  const auto request = sst_request(map, {1, 2, 1.5}, {7, 2, 1.5}, 20000);
  const auto result = make_sst()->plan(request);
  expect_feasible_plan(request, result, 0.05);
  EXPECT_EQ(result.expansions, 20000);
  // Starting at rest it must cover at least 5 m (6 m less the goal radius); the fastest way is
  // full acceleration up to v_max, then cruising.
  const double v = request.limits.v_max, a = request.limits.a_max, d = 5.0;
  EXPECT_GE(result.duration_s, v / a + (d - v * v / (2 * a)) / v - 1e-9);
}

TEST(Sst, RespectsTighterLimitsAndAnotherStepSize) {
  const VoxelMap map = wall_with_window();
  auto request = sst_request(map, {1, 2, 1.5}, {7, 2, 1.5}, 20000);
  request.limits.v_max = 1.5;
  request.limits.a_max = 1.0;
  const auto result =
      make_sst({{"step_size", 0.1}, {"min_steps", 2}, {"max_steps", 10}})->plan(request);
  expect_feasible_plan(request, result, 0.1);
}

TEST(Sst, SameSeedAndIterationsGiveTheSamePlanAlsoFromTwoThreads) {
  const VoxelMap map = wall_with_window();
  const auto request = sst_request(map, {1, 2, 1.5}, {7, 2, 1.5}, 8000, 99);
  const auto first = make_sst()->plan(request);
  const auto second = make_sst()->plan(request);
  ASSERT_EQ(first.status, second.status);
  EXPECT_EQ(first.path, second.path);
  EXPECT_EQ(first.duration_s, second.duration_s);

  FrontEndResult a, b;
  std::thread ta([&] { a = make_sst()->plan(request); });
  std::thread tb([&] { b = make_sst()->plan(request); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.path, first.path);
  EXPECT_EQ(b.path, first.path);

  auto other = request;
  other.seed = 100;
  const auto c = make_sst()->plan(other);
  EXPECT_TRUE(c.path != first.path || c.path.empty());
}

TEST(Sst, EnclosedGoalFailsWithinTheBudget) {
  VoxelMap raw = VoxelMap::covering({0, 0, 0}, {6, 4, 3}, 0.1);
  for (size_t k = 0; k < raw.cell_count(); ++k) {
    const Eigen::Vector3d d = raw.to_center(raw.unlinear(k)) - Eigen::Vector3d(4.5, 2, 1.5);
    const double m = d.cwiseAbs().maxCoeff();
    if (m >= 0.8 && m <= 1.0) raw.set_occupied(k);
  }
  const VoxelMap map = raw.inflated(0.3);
  const auto result = make_sst()->plan(sst_request(map, {1, 1, 1}, {4.5, 2, 1.5}, 3000));
  EXPECT_EQ(result.status, FrontEndStatus::timeout);
  EXPECT_EQ(result.expansions, 3000);
  EXPECT_TRUE(result.states.empty());
}

TEST(Sst, BadStartOrGoalGivesTheMatchingStatus) {
  const VoxelMap map = wall_with_window();
  auto planner = make_sst();
  EXPECT_EQ(planner->plan(sst_request(map, {4, 0.5, 0.5}, {7, 2, 1.5}, 100)).status,
            FrontEndStatus::start_in_collision);
  EXPECT_EQ(planner->plan(sst_request(map, {1, 2, 1.5}, {7, 2, 3.5}, 100)).status,
            FrontEndStatus::goal_in_collision);
  EXPECT_EQ(make_sst({{"min_steps", 30}, {"max_steps", 10}})
                ->plan(sst_request(map, {1, 2, 1.5}, {7, 2, 1.5}, 100))
                .status,
            FrontEndStatus::invalid_input);
}

TEST(Sst, SolvesAGeneratedMazeAndObstacleMap) {
  // Sampling planners are only probabilistically complete: (maze, 21) and (obstacle, 24) are
  // fixed maps the budget solves, so the test checks the plan, not luck.
  for (const auto& [kind, seed] : {std::pair<std::string, int>{"maze", 21}, {"obstacle", 24}}) {
    const GeneratedCase c = generated_case(kind, seed);
    const auto request = sst_request(c.map, c.problem.start, c.problem.goal, 30000);
    SCOPED_TRACE(kind);
    expect_feasible_plan(request, make_sst()->plan(request), 0.05);
  }
}

// Steering controls and informed samples change what SST tries, not what a plan is: the same
// double-integrator invariants hold (exact integration per step, ||v|| <= v_max, ||a|| <= a_max,
// checked chords), on the window map and on generated maps.
TEST(Sst, SteeringAndInformedSamplingKeepThePlanFeasible) {
  const nlohmann::json variants[] = {{{"control", "steer"}},
                                     {{"control", "acceleration"}, {"informed_share", 0.7}},
                                     {{"control", "steer"}, {"informed_share", 0.7}}};
  const VoxelMap map = wall_with_window();
  for (const auto& params : variants) {
    SCOPED_TRACE(params.dump());
    const auto request = sst_request(map, {1, 2, 1.5}, {7, 2, 1.5}, 10000);
    expect_feasible_plan(request, make_sst(params)->plan(request), 0.05);
  }
  for (const auto& [kind, seed] : {std::pair<std::string, int>{"maze", 21}, {"obstacle", 24}}) {
    const GeneratedCase c = generated_case(kind, seed);
    const auto generated = sst_request(c.map, c.problem.start, c.problem.goal, 20000);
    SCOPED_TRACE(kind);
    expect_feasible_plan(generated, make_sst(variants[2])->plan(generated), 0.05);
  }
}

// Steering heads for the samples: on the same 10 generated obstacle problems and iteration
// budget it solves more of them than random accelerations.
TEST(Sst, SteeringSolvesMoreGeneratedProblemsThanRandomAccelerations) {
  int steer = 0, random = 0;
  for (int seed = 30; seed < 40; ++seed) {
    const GeneratedCase c = generated_case("obstacle", static_cast<uint64_t>(seed));
    const auto request = sst_request(c.map, c.problem.start, c.problem.goal, 8000);
    steer += make_sst({{"control", "steer"}})->plan(request).success();
    random += make_sst({{"control", "acceleration"}})->plan(request).success();
  }
  EXPECT_GT(steer, random) << steer << " vs " << random;
}

}  // namespace
}  // namespace mpb

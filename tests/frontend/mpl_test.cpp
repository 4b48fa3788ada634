// MPL: plans follow the double-integrator dynamics exactly, respect the limits, and fail with
// the documented statuses.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "frontend/generated_case.hpp"
#include "frontend/test_maps.hpp"
#include "mpbench/frontend/motion_primitive.hpp"
#include "mpbench/frontend/mpl.hpp"
#include "mpbench/frontend/registry.hpp"

namespace mpb {
namespace {

std::unique_ptr<FrontEnd> mpl(const nlohmann::json& params = nlohmann::json::object()) {
  auto made = make_frontend("mpl", params);
  EXPECT_TRUE(made.ok());
  return std::move(*made);
}

// Plain A* with the admissible free-space bound: the plan is optimal on its lattice.
nlohmann::json optimal(nlohmann::json params = nlohmann::json::object()) {
  params["heuristic_weight"] = 1.0;
  params["heuristic"] = "free_space";
  return params;
}

TEST(MotionPrimitive, SamplesFollowTheClosedFormAndEndExactly) {
  const MotionPrimitive m{{1, 2, 3}, {1, 0, -1}, {2, -2, 0}, 0.5};
  const auto s = m.samples(0.1);
  ASSERT_GE(s.size(), 3u);
  EXPECT_EQ(s.front(), m.p0);
  EXPECT_EQ(s.back(), m.position(0.5));
  EXPECT_TRUE(m.position(0.5).isApprox(Eigen::Vector3d(1.75, 1.75, 2.5)));
  for (size_t k = 1; k < s.size(); ++k) EXPECT_LE((s[k] - s[k - 1]).norm(), 0.1 + 1e-12);
  EXPECT_NEAR(m.cost(10.0), (8.0 + 10.0) * 0.5, 1e-12);
}

TEST(MotionPrimitive, CollisionCheckSeesAThinWallCrossedBetweenEnds) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(40, 10, 10));
  test::fill_box(map, {20, 0, 0}, {20, 9, 9});
  const MotionPrimitive m{{0.5, 0.5, 0.5}, {3, 0, 0}, {0, 0, 0}, 1.0};
  EXPECT_FALSE(m.collision_free(map, 0.1));
  const MotionPrimitive short_one{{0.5, 0.5, 0.5}, {1, 0, 0}, {0, 0, 0}, 1.0};
  EXPECT_TRUE(short_one.collision_free(map, 0.1));
}

TEST(Mpl, FreeSpacePlanFollowsDynamicsAndLimits) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(100, 40, 30));
  FrontEndRequest req;
  req.map = &map;
  req.problem = {{0.5, 2.0, 1.5}, {9.0, 2.5, 1.5}};
  req.budget.iterations = 100000;
  const double dt = 0.5;
  const FrontEndResult r = mpl(optimal({{"dt", dt}}))->plan(req);
  ASSERT_TRUE(r.success()) << r.reason;
  ASSERT_GE(r.states.size(), 2u);
  EXPECT_NEAR(r.duration_s, dt * (r.states.size() - 1), 1e-12);
  for (size_t k = 0; k + 1 < r.states.size(); ++k) {
    const TimedState &s = r.states[k], &n = r.states[k + 1];
    EXPECT_LE((n.p - (s.p + s.v * dt + 0.5 * s.a * dt * dt)).norm(), 1e-9) << k;
    EXPECT_LE((n.v - (s.v + s.a * dt)).norm(), 1e-9) << k;
    EXPECT_LE(s.a.cwiseAbs().maxCoeff(), req.limits.a_max + 1e-12);
    EXPECT_LE(n.v.cwiseAbs().maxCoeff(), req.limits.v_max + 1e-9);
  }
  EXPECT_TRUE(r.states.front().v.isZero());
  EXPECT_LE((r.states.back().p - req.problem.goal).norm(), req.goal_threshold);
  // 7.5 m with v_max 3 and a_max 2 per axis: at least 7.5 / 3 + 3 / 2 / 2... a lower bound of
  // 2.5 s cruise; the time-optimal lattice plan needs a few primitives more, never fewer.
  EXPECT_GE(r.duration_s, 2.5);
  EXPECT_LE(r.duration_s, 6.0);
}

// A jerk primitive against its closed form; its peak speed against dense sampling (the turning
// point of the quadratic velocity lies inside here); the LQMT cost prices the jerk.
TEST(MotionPrimitive, JerkPrimitiveClosedFormPeakSpeedAndCost) {
  const MotionPrimitive m{{1, 2, 3}, {2, 0, -1},   {-2, 2, 0},
                          1.5,       {1, -2, 0.5}, PrimitiveInput::jerk};
  const double T = 1.5;
  const Eigen::Vector3d p_expected(1 + 2 * T - T * T + T * T * T / 6, 2 + T * T - T * T * T / 3,
                                   3 - T + T * T * T / 12);
  EXPECT_TRUE(m.position(T).isApprox(p_expected, 1e-12));
  EXPECT_TRUE(m.velocity(T).isApprox(
      Eigen::Vector3d(2 - 2 * T + 0.5 * T * T, 2 * T - T * T, -1 + 0.25 * T * T), 1e-12));
  EXPECT_TRUE(m.acceleration(T).isApprox(Eigen::Vector3d(-2 + T, 2 - 2 * T, 0.5 * T), 1e-12));
  Eigen::Vector3d dense = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 30000; ++k) dense = dense.cwiseMax(m.velocity(T * k / 30000).cwiseAbs());
  EXPECT_TRUE(m.peak_speed().isApprox(dense, 1e-6)) << m.peak_speed().transpose();
  EXPECT_NEAR(m.peak_speed().y(), 1.0, 1e-12);  // at t = 1, above both ends (0 and 0.75)
  EXPECT_NEAR(m.cost(10.0), (1 + 4 + 0.25 + 10) * T, 1e-12);
  const auto s = m.samples(0.05);
  for (size_t k = 1; k < s.size(); ++k) EXPECT_LE((s[k] - s[k - 1]).norm(), 0.05 + 1e-12);
}

// With jerk inputs the plan is a triple integrator's: consecutive states are joined by a constant
// jerk from the grid, acceleration is continuous and bounded, velocity is bounded along the whole
// primitive, not only at its ends.
TEST(Mpl, JerkInputPlanFollowsTheTripleIntegratorAndLimits) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(100, 40, 30));
  FrontEndRequest req;
  req.map = &map;
  req.problem = {{0.5, 2.0, 1.5}, {8.0, 2.5, 1.0}};
  req.budget.iterations = 200000;
  const double dt = 0.5, j_max = 4.0;
  const FrontEndResult r =
      mpl(optimal({{"input", "jerk"}, {"jerk_max", j_max}, {"dt", dt}}))->plan(req);
  ASSERT_TRUE(r.success()) << r.reason;
  ASSERT_GE(r.states.size(), 2u);
  EXPECT_TRUE(r.states.front().v.isZero() && r.states.front().a.isZero());
  for (size_t k = 0; k + 1 < r.states.size(); ++k) {
    const TimedState &s = r.states[k], &n = r.states[k + 1];
    const Eigen::Vector3d j = (n.a - s.a) / dt;
    for (int i = 0; i < 3; ++i) {  // one of the levels {-j_max, 0, j_max}
      EXPECT_NEAR(std::abs(j[i]) * (std::abs(j[i]) - j_max), 0, 1e-9) << k;
    }
    const MotionPrimitive prim{s.p, s.v, s.a, dt, j, PrimitiveInput::jerk};
    EXPECT_LE((n.p - prim.position(dt)).norm(), 1e-9) << k;
    EXPECT_LE((n.v - prim.velocity(dt)).norm(), 1e-9) << k;
    EXPECT_LE(n.a.cwiseAbs().maxCoeff(), req.limits.a_max + 1e-9) << k;
    for (int q = 0; q <= 50; ++q)
      EXPECT_LE(prim.velocity(dt * q / 50).cwiseAbs().maxCoeff(), req.limits.v_max + 1e-9) << k;
  }
  EXPECT_LE((r.states.back().p - req.problem.goal).norm(), req.goal_threshold);
  EXPECT_NEAR(r.duration_s, dt * (r.states.size() - 1), 1e-12);
  // Smoother inputs cannot be faster: the acceleration-input optimum is a lower bound (same rho;
  // both searches are admissible A* on their lattices, so each plan is optimal for its own).
  const FrontEndResult a = mpl(optimal({{"dt", dt}}))->plan(req);
  ASSERT_TRUE(a.success());
  EXPECT_GE(r.duration_s, a.duration_s - 1e-9);
}

TEST(Mpl, HigherRhoNeverGivesALongerPlan) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(80, 40, 20));
  test::fill_box(map, {40, 0, 0}, {42, 30, 19});
  FrontEndRequest req;
  req.map = &map;
  req.problem = {{0.5, 0.5, 1.0}, {7.5, 0.5, 1.0}};
  req.budget.iterations = 200000;
  const FrontEndResult slow = mpl(optimal({{"rho", 1.0}}))->plan(req);
  const FrontEndResult fast = mpl(optimal({{"rho", 1000.0}}))->plan(req);
  ASSERT_TRUE(slow.success() && fast.success());
  // Optimal under each cost: weighting time more cannot make the optimal plan take longer.
  EXPECT_LE(fast.duration_s, slow.duration_s + 1e-9);
}

TEST(Mpl, ExpansionCapIsTheDocumentedFailure) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(60, 40, 20));
  test::fill_box(map, {40, 20, 5}, {48, 28, 13});
  test::fill_box(map, {42, 22, 7}, {46, 26, 11}, false);
  FrontEndRequest req;
  req.map = &map;
  req.problem = {{0.5, 0.5, 0.5}, map.to_center({44, 24, 9})};
  req.goal_threshold = 0.1;
  // The free-space bound cannot see that the goal is walled in, so the search runs into its cap.
  const FrontEndResult r = mpl({{"heuristic", "free_space"}, {"max_expansions", 500}})->plan(req);
  EXPECT_EQ(r.status, FrontEndStatus::expansion_limit);
  EXPECT_EQ(r.expansions, 500);
  req.budget.iterations = 200;
  EXPECT_EQ(mpl({{"heuristic", "free_space"}})->plan(req).status, FrontEndStatus::timeout);
  // The goal-distance field at the map's resolution proves it: no successor of the start lies in
  // a cube that reaches the goal, so the open list empties after one expansion. (Coarser cubes
  // see through this 2-cell shell: a cube is free when any of its cells is.)
  const FrontEndResult proved = mpl({{"heuristic_cell", 0.1}})->plan(req);
  EXPECT_EQ(proved.status, FrontEndStatus::no_path);
  EXPECT_LE(proved.expansions, 1);
}

// The speed bound is the robot's, a norm: per-axis bounds alone would let a diagonal plan cruise
// at sqrt 2 v_max, which no back-end flying the plan's duration could follow.
TEST(Mpl, SpeedNormStaysWithinVmaxOnADiagonal) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(200, 200, 20));
  FrontEndRequest req;
  req.map = &map;
  req.problem = {{0.5, 0.5, 1.0}, {19.5, 19.5, 1.0}};
  req.budget.iterations = 200000;
  for (const auto& params : {optimal({{"dt", 0.5}}), nlohmann::json::object()}) {
    const FrontEndResult r = mpl(params)->plan(req);
    ASSERT_TRUE(r.success()) << r.reason;
    double top = 0;
    for (const TimedState& s : r.states) top = std::max(top, s.v.norm());
    EXPECT_LE(top, req.limits.v_max + 1e-9) << params.dump();
    // 26.9 m at no more than 3 m/s: never faster than 9 s, and the lattice does cruise.
    EXPECT_GE(r.duration_s, 26.8 / req.limits.v_max) << params.dump();
    EXPECT_GE(top, 0.7 * req.limits.v_max) << params.dump();
  }
}

// The obstacle-aware heuristic heads down the right corridor: on generated mazes it solves with
// far fewer expansions than the free-space bound at the same weight.
TEST(Mpl, DistanceFieldHeuristicExpandsFewerNodesInMazes) {
  int64_t field_total = 0, free_total = 0;
  for (uint64_t seed : {3, 4, 5}) {
    const test::GeneratedCase c = test::generated_case("maze", seed, {{"p", 0.2}});
    FrontEndRequest req;
    req.map = &c.map;
    req.problem = c.problem;
    req.budget.iterations = 400000;
    const FrontEndResult field = mpl({{"heuristic_weight", 3.0}})->plan(req);
    const FrontEndResult free_space =
        mpl({{"heuristic_weight", 3.0}, {"heuristic", "free_space"}})->plan(req);
    ASSERT_TRUE(field.success()) << seed << ": " << field.reason;
    ASSERT_TRUE(free_space.success()) << seed << ": " << free_space.reason;
    field_total += field.expansions;
    free_total += free_space.expansions;
  }
  EXPECT_LT(field_total * 3, free_total) << field_total << " vs " << free_total;
}

TEST(Mpl, RejectsBadParameters) {
  EXPECT_FALSE(make_frontend("mpl", {{"dt", 5.0}}).ok());
  EXPECT_FALSE(make_frontend("mpl", {{"levels", 3}}).ok());
  EXPECT_FALSE(make_frontend("mpl", {{"input", "snap"}}).ok());
  EXPECT_FALSE(make_frontend("mpl", {{"jerk_max", -1.0}}).ok());
}

}  // namespace
}  // namespace mpb

// RRT* front-end: collision-free exact paths, determinism under an iteration budget, statuses.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <utility>

#include "frontend/generated_case.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/frontend/rrtstar.hpp"

namespace mpb {
namespace {

// 10 x 4 x 3 m at 0.1 m; a 0.2 m wall across x = 5 m with a 1.2 m square window, inflated 0.3 m.
VoxelMap wall_with_gap() {
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {10, 4, 3}, 0.1);
  for (int x = 49; x <= 50; ++x)
    for (int y = 0; y < map.dims().y(); ++y)
      for (int z = 0; z < map.dims().z(); ++z) {
        const bool window = y >= 14 && y < 26 && z >= 9 && z < 21;
        if (!window) map.set_occupied({x, y, z});
      }
  return map.inflated(0.3);
}

// Random axis-aligned boxes in a 12 x 8 x 4 m map, kept clear of the start and goal corners.
VoxelMap random_boxes(uint64_t seed) {
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {12, 8, 4}, 0.1);
  Rng rng(seed);
  for (int b = 0; b < 25; ++b) {
    const Eigen::Vector3d c = rng.uniform_in_box({2, 0, 0}, {10, 8, 4});
    const Eigen::Vector3d h = rng.uniform_in_box({0.2, 0.2, 0.5}, {0.8, 0.8, 2.0});
    for (size_t k = 0; k < map.cell_count(); ++k) {
      const Eigen::Vector3d p = map.to_center(map.unlinear(k));
      if (((p - c).cwiseAbs() - h).maxCoeff() <= 0) map.set_occupied(k);
    }
  }
  return map.inflated(0.3);
}

using test::generated_case;
using test::GeneratedCase;

FrontEndRequest rrtstar_request(const VoxelMap& map, Eigen::Vector3d start, Eigen::Vector3d goal,
                                int64_t iterations, uint64_t seed = 7) {
  FrontEndRequest r;
  r.map = &map;
  r.problem = {start, goal};
  r.budget.iterations = iterations;
  r.seed = seed;
  return r;
}

void expect_valid_path(const FrontEndRequest& request, const FrontEndResult& result) {
  ASSERT_TRUE(result.success()) << to_string(result.status) << ": " << result.reason;
  ASSERT_GE(result.path.size(), 2u);
  EXPECT_EQ(result.path.front(), request.problem.start);
  EXPECT_LE((result.path.back() - request.problem.goal).norm(), request.goal_threshold + 1e-9);
  for (size_t i = 1; i < result.path.size(); ++i)
    EXPECT_TRUE(request.map->segment_free(result.path[i - 1], result.path[i])) << "segment " << i;
  EXPECT_NEAR(result.length_m, path_length(result.path), 1e-9);
  EXPECT_GE(result.length_m,
            (request.problem.goal - request.problem.start).norm() - request.goal_threshold - 1e-9);
}

std::unique_ptr<FrontEnd> make_rrtstar(const nlohmann::json& params = nullptr) {
  auto made = make_frontend("rrtstar", params);
  EXPECT_TRUE(made.ok()) << made.error().message;
  return std::move(*made);
}

TEST(RrtStar, FindsCollisionFreePathThroughWindow) {
  const VoxelMap map = wall_with_gap();
  const auto request = rrtstar_request(map, {1, 3.5, 0.5}, {9, 3.5, 2.5}, 4000);
  const auto result = make_rrtstar()->plan(request);
  expect_valid_path(request, result);
  EXPECT_EQ(result.expansions, 4000);
  // The straight line crosses the wall outside the window, so the path must bend through it.
  EXPECT_FALSE(map.segment_free(request.problem.start, request.problem.goal));
}

TEST(RrtStar, SolvesRandomBoxMaps) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const VoxelMap map = random_boxes(seed);
    const auto request = rrtstar_request(map, {0.8, 0.8, 1.0}, {11.2, 7.2, 3.0}, 2000, seed);
    expect_valid_path(request, make_rrtstar()->plan(request));
  }
}

TEST(RrtStar, SameSeedAndIterationsGiveTheSamePathAlsoFromTwoThreads) {
  const VoxelMap map = wall_with_gap();
  const auto request = rrtstar_request(map, {1, 1, 1}, {9, 3, 2}, 2500, 42);
  const auto first = make_rrtstar()->plan(request);
  ASSERT_TRUE(first.success());
  const auto second = make_rrtstar()->plan(request);
  EXPECT_EQ(first.path, second.path);

  FrontEndResult a, b;
  std::thread ta([&] { a = make_rrtstar()->plan(request); });
  std::thread tb([&] { b = make_rrtstar()->plan(request); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.path, first.path);
  EXPECT_EQ(b.path, first.path);

  // And the seed matters: another seed grows another tree.
  auto other = request;
  other.seed = 43;
  EXPECT_NE(make_rrtstar()->plan(other).path, first.path);
}

TEST(RrtStar, WallClockBudgetFindsAPathInOpenSpace) {
  const VoxelMap map = VoxelMap::covering({0, 0, 0}, {10, 4, 3}, 0.1);
  auto request = rrtstar_request(map, {1, 1, 1}, {9, 3, 2}, 0);
  request.budget.iterations.reset();
  request.budget.time_ms = 30;
  const auto result = make_rrtstar()->plan(request);
  expect_valid_path(request, result);
  EXPECT_GT(result.expansions, 0);
}

// With a cost threshold RRT* ends at the first path short enough, long before the budget; without
// one it uses every iteration. Both nearest-neighbour structures find valid paths.
TEST(RrtStar, CostThresholdEndsThePlanAtAShortEnoughPath) {
  const VoxelMap map = VoxelMap::covering({0, 0, 0}, {10, 4, 3}, 0.1);
  const auto request = rrtstar_request(map, {1, 1, 1}, {9, 3, 2}, 20000);
  const double straight = (request.problem.goal - request.problem.start).norm();
  const auto stopped = make_rrtstar({{"cost_threshold", 1.5}})->plan(request);
  expect_valid_path(request, stopped);
  EXPECT_LT(stopped.expansions, 20000);
  // OMPL's path ends in the goal ball; ours may add the last leg to the goal itself.
  EXPECT_LE(stopped.length_m, 1.5 * straight + request.goal_threshold + 1e-9);
  const auto full = make_rrtstar()->plan(request);
  expect_valid_path(request, full);
  EXPECT_EQ(full.expansions, 20000);
  expect_valid_path(request, make_rrtstar({{"nearest_neighbors", "gnat"}})->plan(request));
}

TEST(RrtStar, EnclosedGoalFailsWithinTheBudget) {
  VoxelMap raw = VoxelMap::covering({0, 0, 0}, {6, 4, 3}, 0.1);
  // A closed 1.6 m box shell around the goal.
  for (size_t k = 0; k < raw.cell_count(); ++k) {
    const Eigen::Vector3d d = (raw.to_center(raw.unlinear(k)) - Eigen::Vector3d(4.5, 2, 1.5));
    const double m = d.cwiseAbs().maxCoeff();
    if (m >= 0.8 && m <= 1.0) raw.set_occupied(k);
  }
  const VoxelMap map = raw.inflated(0.3);
  const auto request = rrtstar_request(map, {1, 1, 1}, {4.5, 2, 1.5}, 1500);
  const auto result = make_rrtstar()->plan(request);
  EXPECT_FALSE(result.success());
  EXPECT_EQ(result.status, FrontEndStatus::timeout);
  EXPECT_EQ(result.expansions, 1500);
  EXPECT_TRUE(result.path.empty());
}

TEST(RrtStar, BadStartOrGoalGivesTheMatchingStatus) {
  const VoxelMap map = wall_with_gap();
  auto planner = make_rrtstar();
  EXPECT_EQ(planner->plan(rrtstar_request(map, {5, 1, 1}, {9, 3, 2}, 100)).status,
            FrontEndStatus::start_in_collision);
  EXPECT_EQ(planner->plan(rrtstar_request(map, {-1, 1, 1}, {9, 3, 2}, 100)).status,
            FrontEndStatus::start_in_collision);
  EXPECT_EQ(planner->plan(rrtstar_request(map, {1, 1, 1}, {5, 1, 1}, 100)).status,
            FrontEndStatus::goal_in_collision);
  EXPECT_EQ(planner->plan(rrtstar_request(map, {1, 1, 1}, {9, 3, 7}, 100)).status,
            FrontEndStatus::goal_in_collision);
}

TEST(RrtStar, RejectsOutOfRangeParameters) {
  EXPECT_FALSE(make_frontend("rrtstar", {{"range", 0.0}}).ok());
  EXPECT_FALSE(make_frontend("rrtstar", {{"no_such_knob", 1}}).ok());
  EXPECT_TRUE(make_frontend("rrtstar", {{"goal_bias", 0.2}}).ok());
}

TEST(RrtStar, SolvesAGeneratedMazeAndObstacleMap) {
  // Sampling planners are only probabilistically complete: (maze, 21) and (obstacle, 24) are
  // fixed maps the budget solves, so the test checks the plan, not luck.
  for (const auto& [kind, seed] : {std::pair<std::string, int>{"maze", 21}, {"obstacle", 24}}) {
    const GeneratedCase c = generated_case(kind, seed);
    const auto request = rrtstar_request(c.map, c.problem.start, c.problem.goal, 3000);
    SCOPED_TRACE(kind);
    expect_valid_path(request, make_rrtstar()->plan(request));
  }
}

// Informed samples keep the paths valid, and on generated mazes they find a first path within
// fewer iterations than uniform samples (same seeds, same budget, more problems solved).
TEST(RrtStar, InformedSamplingSolvesMoreMazesWithinASmallBudget) {
  int informed = 0, uniform = 0;
  for (uint64_t seed = 40; seed < 50; ++seed) {
    const GeneratedCase c = generated_case("maze", seed, {{"p", 0.1}});
    const auto request = rrtstar_request(c.map, c.problem.start, c.problem.goal, 600);
    const auto a = make_rrtstar({{"informed_share", 0.7}})->plan(request);
    if (a.success()) {
      ++informed;
      expect_valid_path(request, a);
    }
    uniform += make_rrtstar({{"informed_share", 0.0}})->plan(request).success();
  }
  EXPECT_GT(informed, uniform) << informed << " vs " << uniform;
}

}  // namespace
}  // namespace mpb

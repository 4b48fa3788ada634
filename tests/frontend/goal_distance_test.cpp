// The goal-distance field of the kinodynamic heuristics: free-space values against the Euclidean
// distance, detours through a gap against the grid-search reference, and unreachable cubes.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "frontend/test_maps.hpp"
#include "mpbench/frontend/goal_distance.hpp"
#include "mpbench/frontend/grid_search.hpp"

namespace mpb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Without obstacles the field is the distance to the goal ball, up to the cube (where a point
// lies inside its cube) and the 26-connected steps (at most 8 % longer than a straight line).
TEST(GoalDistance, FreeSpaceMatchesTheEuclideanDistanceToTheBall) {
  const VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(100, 60, 30));
  const Eigen::Vector3d goal(8.0, 4.0, 1.5);
  const double radius = 1.0;
  const GoalDistance field(map, goal, radius, 0.3);
  EXPECT_NEAR(field.cell(), 0.3, 1e-12);
  EXPECT_EQ(field.cube_count(), 34 * 20 * 10);
  Rng rng(7);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d p = rng.uniform_in_box(
        Eigen::Vector3d::Zero(), map.max_corner() - Eigen::Vector3d::Constant(1e-6));
    const double exact = std::max(0.0, (p - goal).norm() - radius);
    const double slack = std::sqrt(3.0) * field.cell();
    EXPECT_GE(field(p), exact - slack) << p.transpose();
    EXPECT_LE(field(p), 1.09 * exact + slack) << p.transpose();
  }
  EXPECT_EQ(field(goal), 0.0);
  EXPECT_EQ(field(Eigen::Vector3d(-0.1, 1, 1)), kInf);  // outside the map
  EXPECT_EQ(field(Eigen::Vector3d(10.0, 1, 1)), kInf);  // x = 10 m is the map's far face
}

// A wall across the map with one window: beyond the wall the field goes round through the
// window, as the exact grid search does (within the coarsening error).
TEST(GoalDistance, DetoursThroughTheOnlyGapLikeTheGridSearch) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(80, 80, 10));
  test::fill_box(map, {40, 0, 0}, {42, 79, 9});
  test::fill_box(map, {40, 70, 0}, {42, 75, 9}, false);  // the window, near y = 7.3 m
  const Eigen::Vector3d goal(7.0, 1.0, 0.5);
  const GoalDistance field(map, goal, 0.5, 0.2);
  GridSearch search;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.0, 1.0, 0.5), Eigen::Vector3d(2.0, 4.0, 0.5),
                                   Eigen::Vector3d(3.5, 0.5, 0.5)}) {
    const GridSearchResult ref =
        search.search(map, map.to_index(p), map.to_index(goal), GridExpansion::astar, 0, 10000000);
    ASSERT_EQ(ref.status, FrontEndStatus::solved);
    // The grid path ends at the goal's centre, the field at the ball: the ball's radius apart.
    const double reference = ref.cost - 0.5;
    EXPECT_GT(reference, (goal - p).norm() + 4.0);  // the detour is real
    EXPECT_NEAR(field(p), reference, 0.1 * reference + 0.5) << p.transpose();
  }
}

// A closed box around the goal: nothing outside reaches it, inside everything does.
TEST(GoalDistance, CubesThatCannotReachTheGoalAreInfinite) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(60, 40, 20));
  test::fill_box(map, {40, 20, 5}, {48, 28, 13});
  test::fill_box(map, {42, 22, 7}, {46, 26, 11}, false);
  const Eigen::Vector3d goal = map.to_center({44, 24, 9});
  const GoalDistance field(map, goal, 0.1, 0.1);
  EXPECT_FALSE(field.reachable(Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_FALSE(field.reachable(Eigen::Vector3d(3.9, 2.4, 0.9)));  // just outside the shell
  EXPECT_TRUE(field.reachable(goal));
  EXPECT_TRUE(field.reachable(map.to_center({42, 22, 7})));
  // Coarser cubes (any free cell makes a cube free) may see through the 2-cell shell, never
  // less: the coarse free space contains the fine one.
  const GoalDistance coarse(map, goal, 0.1, 0.4);
  EXPECT_TRUE(coarse.reachable(map.to_center({42, 22, 7})));
}

}  // namespace
}  // namespace mpb

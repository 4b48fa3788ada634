// JPS against its reference: the same optimal cost as 26-connected A* on many random maps, with
// fewer expansions; plus hand-checked costs and the failure statuses of the grid search.
#include <cmath>

#include <gtest/gtest.h>

#include "frontend/test_maps.hpp"
#include "mpbench/frontend/astar.hpp"
#include "mpbench/frontend/grid_search.hpp"
#include "mpbench/frontend/jps.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

using test::MapKind;

TEST(GridSearch, FreeSpaceCostIsOctileDistance) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(20, 20, 20));
  GridSearch search;
  // (0,0,0) -> (9,5,2): 2 cube diagonals, 3 face diagonals, 4 straight moves.
  const double expected = 0.1 * (2 * std::sqrt(3.0) + 3 * std::sqrt(2.0) + 4);
  for (GridExpansion mode : {GridExpansion::astar, GridExpansion::jps}) {
    auto r = search.search(map, {0, 0, 0}, {9, 5, 2}, mode, 1e9, -1);
    ASSERT_EQ(r.status, FrontEndStatus::solved);
    EXPECT_NEAR(r.cost, expected, 1e-12);
    EXPECT_EQ(r.cells.front(), Eigen::Vector3i(0, 0, 0));
    EXPECT_EQ(r.cells.back(), Eigen::Vector3i(9, 5, 2));
  }
}

TEST(GridSearch, DoesNotCutCornersBetweenBlockedCells) {
  // Two cells touching only along an edge: the diagonal between them sweeps two blocked cells,
  // so the path must go around (cost 2 cells, not sqrt 2).
  VoxelMap map(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3i(3, 3, 1));
  map.set_occupied(Eigen::Vector3i(1, 0, 0));
  map.set_occupied(Eigen::Vector3i(0, 1, 0));
  GridSearch search;
  for (GridExpansion mode : {GridExpansion::astar, GridExpansion::jps}) {
    auto r = search.search(map, {0, 0, 0}, {1, 1, 0}, mode, 1e9, -1);
    EXPECT_EQ(r.status, FrontEndStatus::no_path);
  }
  map.set_occupied(Eigen::Vector3i(0, 1, 0), false);
  for (GridExpansion mode : {GridExpansion::astar, GridExpansion::jps}) {
    auto r = search.search(map, {0, 0, 0}, {1, 1, 0}, mode, 1e9, -1);
    ASSERT_EQ(r.status, FrontEndStatus::solved);
    EXPECT_NEAR(r.cost, 2.0, 1e-12);
  }
}

TEST(GridSearch, EnclosedGoalExhaustsTheRegionWithNoPath) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(60, 40, 20));
  test::fill_box(map, {40, 20, 8}, {44, 24, 12});
  test::fill_box(map, {41, 21, 9}, {43, 23, 11}, false);  // a hollow cube around the goal
  GridSearch search;
  for (GridExpansion mode : {GridExpansion::astar, GridExpansion::jps}) {
    auto r = search.search(map, {2, 2, 2}, {42, 22, 10}, mode, 1e9, -1);
    EXPECT_EQ(r.status, FrontEndStatus::no_path);
    EXPECT_GT(r.expansions, 0);
  }
}

TEST(GridSearch, ExpansionCapStopsWithTimeout) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(50, 50, 10));
  test::fill_box(map, {25, 0, 0}, {25, 48, 9});
  GridSearch search;
  auto r = search.search(map, {1, 1, 1}, {48, 1, 1}, GridExpansion::astar, 1e9, 10);
  EXPECT_EQ(r.status, FrontEndStatus::timeout);
  EXPECT_EQ(r.expansions, 10);
}

// The acceptance property: on 160 seeded maps of four kinds, JPS (with either heuristic) and A*
// with the column heuristic find a path exactly when plain A* does, at the same cost; JPS expands
// fewer cells in total. Plain A* with the octile heuristic is the reference.
TEST(Jps, CostEqualsAstarOnRandomMaps) {
  GridSearch reference, other;
  int solved = 0, compared = 0;
  int64_t jps_expansions = 0, astar_expansions = 0;
  const MapKind kinds[] = {MapKind::boxes, MapKind::walls, MapKind::noise, MapKind::pillars};
  const struct {
    GridExpansion mode;
    GridHeuristic heuristic;
  } variants[] = {{GridExpansion::jps, GridHeuristic::column},
                  {GridExpansion::jps, GridHeuristic::octile},
                  {GridExpansion::astar, GridHeuristic::column}};
  for (uint64_t seed = 0; seed < 160; ++seed) {
    const MapKind kind = kinds[seed % 4];
    const VoxelMap map = test::random_map(kind, seed, {36, 28, 12});
    Rng rng(derive_seed(seed, 7));
    auto s = test::random_free_point(map, rng), g = test::random_free_point(map, rng);
    ASSERT_TRUE(s && g);
    const auto sc = map.to_index(*s), gc = map.to_index(*g);
    auto a = reference.search(map, sc, gc, GridExpansion::astar, 1e9, -1);
    ++compared;
    for (const auto& v : variants) {
      auto j = other.search(map, sc, gc, v.mode, 1e9, -1, v.heuristic);
      ASSERT_EQ(a.status, j.status) << "seed " << seed;
      if (a.status != FrontEndStatus::solved) continue;
      EXPECT_NEAR(j.cost, a.cost, 1e-9) << "seed " << seed << " kind " << static_cast<int>(kind)
                                        << " heuristic " << static_cast<int>(v.heuristic);
      if (v.mode == GridExpansion::jps && v.heuristic == GridHeuristic::octile)
        jps_expansions += j.expansions;
    }
    if (a.status != FrontEndStatus::solved) continue;
    ++solved;
    astar_expansions += a.expansions;
  }
  EXPECT_EQ(compared, 160);
  EXPECT_GE(solved, 130);
  EXPECT_LT(jps_expansions, astar_expansions);
}

// Where walls span the height, the column heuristic is nearly exact: on the pillar maps it
// expands far fewer cells than octile (same costs, checked above).
TEST(Jps, ColumnHeuristicExpandsFewerCellsBetweenFullHeightWalls) {
  GridSearch search;
  int64_t column = 0, octile = 0;
  for (uint64_t seed = 3; seed < 160; seed += 4) {
    const VoxelMap map = test::random_map(MapKind::pillars, seed, {36, 28, 12});
    Rng rng(derive_seed(seed, 7));
    const auto sc = map.to_index(*test::random_free_point(map, rng));
    const auto gc = map.to_index(*test::random_free_point(map, rng));
    column +=
        search.search(map, sc, gc, GridExpansion::jps, 1e9, -1, GridHeuristic::column).expansions;
    octile +=
        search.search(map, sc, gc, GridExpansion::jps, 1e9, -1, GridHeuristic::octile).expansions;
  }
  EXPECT_LT(static_cast<double>(column), 0.8 * static_cast<double>(octile));
}

// A goal column walled in over the full height is unreachable in the projection too, so the
// column heuristic reports no_path before expanding anything; octile has to exhaust the region.
TEST(Jps, ColumnHeuristicRejectsAnEnclosedColumnWithoutExpanding) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(60, 40, 10));
  test::fill_box(map, {40, 20, 0}, {44, 24, 9});
  test::fill_box(map, {41, 21, 0}, {43, 23, 9}, false);  // a hollow full-height tower
  GridSearch search;
  auto column = search.search(map, {2, 2, 2}, {42, 22, 5}, GridExpansion::jps, 1e9, -1,
                              GridHeuristic::column);
  EXPECT_EQ(column.status, FrontEndStatus::no_path);
  EXPECT_EQ(column.expansions, 0);
  auto octile = search.search(map, {2, 2, 2}, {42, 22, 5}, GridExpansion::jps, 1e9, -1,
                              GridHeuristic::octile);
  EXPECT_EQ(octile.status, FrontEndStatus::no_path);
  EXPECT_GT(octile.expansions, 0);
}

// The same on generated maps (6 mazes, 6 obstacle fields of 8 x 5 x 3 m, inflated by 0.3 m),
// two problems each.
TEST(Jps, CostEqualsAstarOnGeneratedMaps) {
  GridSearch jps, astar;
  int solved = 0;
  int64_t jps_expansions = 0, astar_expansions = 0;
  const nlohmann::json size = {{"size_x", 8.0}, {"size_y", 5.0}, {"size_z", 3.0}};
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    auto env = generate_environment(seed % 2 ? "maze" : "obstacle", size, seed);
    ASSERT_TRUE(env.ok()) << env.error().message;
    const VoxelMap map = env->rasterize(0.1).inflated(0.3);
    for (const Problem& p : sample_problems(map, env->record, 2, seed, 4.0)) {
      const auto sc = map.to_index(p.start), gc = map.to_index(p.goal);
      auto a = astar.search(map, sc, gc, GridExpansion::astar, 1e9, -1);
      auto j = jps.search(map, sc, gc, GridExpansion::jps, 1e9, -1, GridHeuristic::column);
      ASSERT_EQ(a.status, FrontEndStatus::solved) << "seed " << seed;  // problems are connected
      ASSERT_EQ(j.status, FrontEndStatus::solved) << "seed " << seed;
      EXPECT_NEAR(j.cost, a.cost, 1e-9) << "seed " << seed;
      jps_expansions += j.expansions;
      astar_expansions += a.expansions;
      ++solved;
    }
  }
  EXPECT_GE(solved, 20);
  // In total: on a short, nearly straight problem the bounded jumps can cost a few more.
  EXPECT_LT(jps_expansions, astar_expansions);
}

TEST(Jps, WaypointSegmentsAreCollisionFreeAndCostMatchesLength) {
  JpsFrontEnd jps{*resolve_params(JpsFrontEnd::param_specs(), nullptr, "jps")};
  for (uint64_t seed = 200; seed < 230; ++seed) {
    const VoxelMap map = test::random_map(MapKind::boxes, seed, {40, 30, 10});
    Rng rng(seed);
    FrontEndRequest req;
    req.map = &map;
    req.problem.start = *test::random_free_point(map, rng);
    req.problem.goal = *test::random_free_point(map, rng);
    req.budget.iterations = 1000000;
    auto r = jps.plan(req);
    if (!r.success()) continue;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), req.problem.start);
    EXPECT_EQ(r.path.back(), req.problem.goal);
    for (size_t k = 1; k < r.path.size(); ++k)
      EXPECT_TRUE(map.segment_free(r.path[k - 1], r.path[k])) << "seed " << seed << " k " << k;
    // Start and goal are cell centres here, so the waypoint length is the grid cost.
    GridSearch reference;
    auto a = reference.search(map, map.to_index(req.problem.start), map.to_index(req.problem.goal),
                              GridExpansion::astar, 1e9, -1);
    EXPECT_NEAR(r.length_m, a.cost, 1e-9);
  }
}

}  // namespace
}  // namespace mpb

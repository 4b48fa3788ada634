// JPS and A* against an independent reference (a textbook Dijkstra written here, sharing no code
// with the grid search): the same optimal cost on many random maps, JPS with fewer generated
// successors; plus hand-checked costs, the open list, and the failure statuses of the search.
#include <cmath>
#include <queue>

#include <gtest/gtest.h>

#include "frontend/test_maps.hpp"
#include "mpbench/frontend/astar.hpp"
#include "mpbench/frontend/bucket_queue.hpp"
#include "mpbench/frontend/grid_search.hpp"
#include "mpbench/frontend/jps.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

using test::MapKind;

// Optimal 26-connected cost in cells with the planners' move rule (every cell a move sweeps is
// free), by Dijkstra on a binary heap; infinity when the goal is unreachable.
double reference_cost(const VoxelMap& map, const Eigen::Vector3i& start,
                      const Eigen::Vector3i& goal) {
  std::vector<double> dist(map.cell_count(), INFINITY);
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[map.linear(start)] = 0;
  open.push({0, map.linear(start)});
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > dist[k]) continue;
    const Eigen::Vector3i c = map.unlinear(k);
    if (c == goal) return d;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          bool free = true;  // the box from c to c + (dx, dy, dz), c excluded
          for (int m = 1; m < 8 && free; ++m) {
            const Eigen::Vector3i s =
                c + Eigen::Vector3i(m & 1 ? dx : 0, m & 2 ? dy : 0, m & 4 ? dz : 0);
            free = map.in_bounds(s) && !map.occupied(s);
          }
          if (!free) continue;
          const size_t n = map.linear(c + Eigen::Vector3i(dx, dy, dz));
          const double nd = d + std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          if (nd < dist[n]) {
            dist[n] = nd;
            open.push({nd, n});
          }
        }
  }
  return INFINITY;
}

TEST(BucketQueue, PopsByBucketLastInFirstOutAndKeepsItsLowerBound) {
  BucketQueue q;
  q.reset(10.0, 0.5, 4.0);
  q.push(11.2, 1);
  q.push(10.1, 2);
  q.push(10.3, 3);  // same bucket as 10.1, pushed later: popped first
  q.push(13.9, 4);
  int32_t e = -1;
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e, 3);
  EXPECT_DOUBLE_EQ(q.lower_bound(), 10.0);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e, 2);
  q.push(10.2, 5);  // into the current bucket, last in: next out
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e, 5);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e, 1);
  EXPECT_DOUBLE_EQ(q.lower_bound(), 11.0);
  q.push(10.6, 6);  // below the current bucket
  EXPECT_EQ(q.lower_bound(), -INFINITY);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e, 6);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e, 4);
  EXPECT_LE(q.lower_bound(), 13.9);
  EXPECT_TRUE(q.empty());
  EXPECT_FALSE(q.pop(e));
}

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

// The acceptance property: on 160 seeded maps of four kinds, A* and JPS (either heuristic, jumps
// of one cell and of up to six) find a path exactly when the reference Dijkstra does, at its
// cost; JPS generates fewer successors than A* in total.
TEST(Jps, CostEqualsReferenceOnRandomMaps) {
  GridSearch search;
  int solved = 0;
  int64_t jps_generated = 0, astar_generated = 0;
  const MapKind kinds[] = {MapKind::boxes, MapKind::walls, MapKind::noise, MapKind::pillars};
  const struct {
    GridExpansion mode;
    GridHeuristic heuristic;
    int max_jump;
  } variants[] = {{GridExpansion::astar, GridHeuristic::octile, 1},
                  {GridExpansion::astar, GridHeuristic::column, 1},
                  {GridExpansion::jps, GridHeuristic::column, 1},
                  {GridExpansion::jps, GridHeuristic::octile, 1},
                  {GridExpansion::jps, GridHeuristic::column, 6}};
  for (uint64_t seed = 0; seed < 160; ++seed) {
    const MapKind kind = kinds[seed % 4];
    const VoxelMap map = test::random_map(kind, seed, {36, 28, 12});
    Rng rng(derive_seed(seed, 7));
    auto s = test::random_free_point(map, rng), g = test::random_free_point(map, rng);
    ASSERT_TRUE(s && g);
    const auto sc = map.to_index(*s), gc = map.to_index(*g);
    const double reference = reference_cost(map, sc, gc);
    for (const auto& v : variants) {
      auto r = search.search(map, sc, gc, v.mode, 1e9, -1, v.heuristic, v.max_jump);
      ASSERT_EQ(r.status,
                std::isfinite(reference) ? FrontEndStatus::solved : FrontEndStatus::no_path)
          << "seed " << seed;
      if (r.status != FrontEndStatus::solved) continue;
      EXPECT_NEAR(r.cost, reference * map.resolution(), 1e-9)
          << "seed " << seed << " kind " << static_cast<int>(kind) << " mode "
          << static_cast<int>(v.mode) << " heuristic " << static_cast<int>(v.heuristic)
          << " max_jump " << v.max_jump;
      if (v.heuristic != GridHeuristic::octile || v.max_jump != 1) continue;
      (v.mode == GridExpansion::jps ? jps_generated : astar_generated) += r.generated;
    }
    solved += std::isfinite(reference) ? 1 : 0;
  }
  EXPECT_GE(solved, 130);
  EXPECT_LT(jps_generated, astar_generated / 2);
}

// Cells of one bucket leave the open list in no order of f, so the search must keep correcting
// labels until no open cell could still lead to a cheaper goal. With buckets 4 cells wide the
// order is far from best-first; the cost must still be the reference's.
TEST(Jps, CostIsExactWhateverTheBucketWidth) {
  GridSearch search;
  search.set_bucket_width(4.0);
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const VoxelMap map =
        test::random_map(seed % 2 ? MapKind::boxes : MapKind::walls, seed, {36, 28, 12});
    Rng rng(derive_seed(seed, 7));
    const auto sc = map.to_index(*test::random_free_point(map, rng));
    const auto gc = map.to_index(*test::random_free_point(map, rng));
    const double reference = reference_cost(map, sc, gc);
    if (!std::isfinite(reference)) continue;
    for (GridExpansion mode : {GridExpansion::astar, GridExpansion::jps}) {
      auto r = search.search(map, sc, gc, mode, 1e9, -1, GridHeuristic::octile);
      ASSERT_EQ(r.status, FrontEndStatus::solved);
      EXPECT_NEAR(r.cost, reference * map.resolution(), 1e-9) << "seed " << seed;
    }
  }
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
TEST(Jps, CostEqualsReferenceOnGeneratedMaps) {
  GridSearch jps, astar;
  int solved = 0;
  int64_t jps_generated = 0, astar_generated = 0;
  const nlohmann::json size = {{"size_x", 8.0}, {"size_y", 5.0}, {"size_z", 3.0}};
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    auto env = generate_environment(seed % 2 ? "maze" : "obstacle", size, seed);
    ASSERT_TRUE(env.ok()) << env.error().message;
    const VoxelMap map = env->rasterize(0.1).inflated(0.3);
    for (const Problem& p : sample_problems(map, env->record, 2, seed, 4.0)) {
      const auto sc = map.to_index(p.start), gc = map.to_index(p.goal);
      const double reference = reference_cost(map, sc, gc) * map.resolution();
      auto a = astar.search(map, sc, gc, GridExpansion::astar, 1e9, -1);
      auto j = jps.search(map, sc, gc, GridExpansion::jps, 1e9, -1, GridHeuristic::column);
      ASSERT_EQ(a.status, FrontEndStatus::solved) << "seed " << seed;  // problems are connected
      ASSERT_EQ(j.status, FrontEndStatus::solved) << "seed " << seed;
      EXPECT_NEAR(a.cost, reference, 1e-9) << "seed " << seed;
      EXPECT_NEAR(j.cost, reference, 1e-9) << "seed " << seed;
      jps_generated += j.generated;
      astar_generated += a.generated;
      ++solved;
    }
  }
  EXPECT_GE(solved, 20);
  EXPECT_LT(jps_generated, astar_generated / 2);
}

// The feasibility filter and JPS agree (issue 12 item 2): sample_problems keeps a pair only when
// start and goal share a 6-connected free component of the inflated map, which is exactly what
// the grid planners' no-corner-cutting moves connect; so on the paper's default 20 x 10 x 5 m
// obstacle maps at 0.1 m every kept problem is solved by JPS, with a deterministic expansion
// cap in place of the wall clock, at A*'s cost.
TEST(Jps, SolvesEveryFeasibilityFilteredProblemOnDefaultObstacleMaps) {
  JpsFrontEnd jps{*resolve_params(JpsFrontEnd::param_specs(), nullptr, "jps")};
  GridSearch astar;
  int checked = 0;
  for (uint64_t seed = 600; seed < 612; ++seed) {
    auto env = generate_environment("obstacle", nlohmann::json::object(), seed);
    ASSERT_TRUE(env.ok()) << env.error().message;
    const VoxelMap map = env->rasterize(0.1).inflated(0.3);
    for (const Problem& p : sample_problems(map, env->record, 2, seed)) {
      FrontEndRequest req;
      req.map = &map;
      req.problem = p;
      req.budget.iterations = 20000000;  // far above any search on 10^6 cells: never the limit
      const FrontEndResult r = jps.plan(req);
      ASSERT_TRUE(r.success()) << "seed " << seed << ": " << r.reason;
      const auto a = astar.search(map, map.to_index(p.start), map.to_index(p.goal),
                                  GridExpansion::astar, 1e9, -1);
      ASSERT_EQ(a.status, FrontEndStatus::solved) << "seed " << seed;
      const auto j = astar.search(map, map.to_index(p.start), map.to_index(p.goal),
                                  GridExpansion::jps, 1e9, -1, GridHeuristic::column);
      EXPECT_NEAR(j.cost, a.cost, 1e-9) << "seed " << seed;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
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
    const double reference =
        reference_cost(map, map.to_index(req.problem.start), map.to_index(req.problem.goal));
    EXPECT_NEAR(r.length_m, reference * map.resolution(), 1e-9);
  }
}

}  // namespace
}  // namespace mpb

#include "mpbench/map/maze.hpp"

#include <gtest/gtest.h>

#include <queue>

#include "mpbench/map/ecs.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {
namespace {

// Cells reachable from cell 0 through removed walls.
int reachable_cells(const MazeLayout& m) {
  std::vector<std::vector<int>> adj(static_cast<size_t>(m.nx * m.ny));
  for (int w = 0; w < m.wall_count(); ++w)
    if (!m.standing[w]) {
      adj[m.a[w]].push_back(m.b[w]);
      adj[m.b[w]].push_back(m.a[w]);
    }
  std::vector<bool> seen(adj.size(), false);
  std::queue<int> q;
  q.push(0);
  seen[0] = true;
  int count = 0;
  while (!q.empty()) {
    const int c = q.front();
    q.pop();
    ++count;
    for (int n : adj[c])
      if (!seen[n]) seen[n] = true, q.push(n);
  }
  return count;
}

int removed(const MazeLayout& m) {
  return static_cast<int>(std::count(m.standing.begin(), m.standing.end(), false));
}

TEST(Maze, WithoutDeletionIsASpanningTree) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    const MazeLayout m = build_maze_layout(10, 5, 0.0, rng);
    EXPECT_EQ(m.wall_count(), 9 * 5 + 10 * 4);
    // A tree on 50 cells has 49 edges; connected with that many edges means no cycle, so
    // exactly one path joins any two cells.
    EXPECT_EQ(removed(m), 50 - 1) << "seed " << seed;
    EXPECT_EQ(m.removed_by_tree, 49);
    EXPECT_EQ(m.removed_by_p, 0);
    EXPECT_EQ(reachable_cells(m), 50) << "seed " << seed;
  }
}

TEST(Maze, ShareOfDeletedWallsGrowsWithP) {
  double previous = -1;
  for (double p : {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}) {
    int deleted = 0, walls = 0;
    for (uint64_t seed = 1; seed <= 30; ++seed) {
      Rng rng(seed);
      const MazeLayout m = build_maze_layout(10, 5, p, rng);
      deleted += removed(m);
      walls += m.wall_count();
      EXPECT_EQ(reachable_cells(m), 50);
    }
    const double share = double(deleted) / walls;
    EXPECT_GT(share, previous) << "p " << p;
    previous = share;
  }
  EXPECT_EQ(previous, 1.0);  // p = 1 deletes every interior wall
}

TEST(Maze, DefaultsAndFixedProblem) {
  auto env = generate_environment("maze", nlohmann::json::object(), 5);
  ASSERT_TRUE(env.ok()) << env.error().message;
  EXPECT_EQ(env->size, Eigen::Vector3d(20, 10, 5));
  EXPECT_EQ(env->record.kind, "maze");
  EXPECT_EQ(env->record.seed, 5u);
  EXPECT_EQ(env->record.params["cell_size"], 2.0);
  EXPECT_EQ(env->record.params["wall_height"], 5.0);  // 0 resolves to the full height
  ASSERT_TRUE(env->record.fixed_problem.has_value());
  EXPECT_EQ(env->record.fixed_problem->start, Eigen::Vector3d(1, 1, 2.5));
  EXPECT_EQ(env->record.fixed_problem->goal, Eigen::Vector3d(19, 9, 2.5));
  const VoxelMap map = env->rasterize(0.1);
  EXPECT_EQ(map.dims(), Eigen::Vector3i(200, 100, 50));
  EXPECT_EQ(map.record.kind, "maze");
  EXPECT_TRUE(map.free(env->record.fixed_problem->start));
  EXPECT_TRUE(map.free(env->record.fixed_problem->goal));
}

TEST(Maze, WallsAreExactlyOneEcsCellThickAndBordersStay) {
  auto env = generate_environment("maze", {{"p", 1.0}}, 2);  // only the border is left
  ASSERT_TRUE(env.ok());
  for (double res : {0.1, 0.2}) {
    const VoxelMap m = env->rasterize(res);
    const int t = static_cast<int>(std::lround(0.2 / res));  // wall thickness in cells
    const Eigen::Vector3i d = m.dims();
    for (size_t k = 0; k < m.cell_count(); ++k) {
      const Eigen::Vector3i i = m.unlinear(k);
      const bool border = i.x() < t || i.x() >= d.x() - t || i.y() < t || i.y() >= d.y() - t;
      ASSERT_EQ(m.occupied(k), border) << "res " << res << " cell " << i.transpose();
    }
  }
  // With p = 0, at 0.2 m: border 2*(100+50)-4 = 296 columns, plus 49 interior walls of
  // 10 (+1 where a post reaches past) cells; every wall is one cell thick at full height.
  auto tree = generate_environment("maze", {{"p", 0.0}}, 2);
  const Ecs e = compute_ecs(tree->rasterize(0.2));
  EXPECT_GT(e.density, 296.0 / 5000);
  EXPECT_LT(e.density, (296.0 + 49 * 11) / 5000);
}

TEST(Maze, SameSeedSameMapAndRecordReproduces) {
  auto a = generate_environment("maze", {{"p", 0.4}}, 11);
  auto b = generate_environment("maze", a->record.params, 11);
  auto c = generate_environment("maze", {{"p", 0.4}}, 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->rasterize(0.1).occupancy(), b->rasterize(0.1).occupancy());
  EXPECT_NE(a->rasterize(0.1).occupancy(), c->rasterize(0.1).occupancy());
  EXPECT_EQ(a->record.params, b->record.params);
}

TEST(Maze, RejectsBadParameters) {
  auto unknown = generate_environment("maze", {{"pp", 0.1}}, 1);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("'pp'"), std::string::npos);
  auto negative = generate_environment("maze", {{"size_x", -20}}, 1);
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.error().message.find("size_x"), std::string::npos);
  EXPECT_FALSE(generate_environment("maze", {{"p", 1.5}}, 1).ok());
  EXPECT_FALSE(generate_environment("maze", {{"wall_thickness", 1.5}}, 1).ok());
  EXPECT_FALSE(generate_environment("castle", nlohmann::json::object(), 1).ok());
}

}  // namespace
}  // namespace mpb

#include "mpbench/map/problems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "mpbench/core/rng.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {
namespace {

VoxelMap random_problem_map(uint64_t seed, const Eigen::Vector3i& dims, double fill) {
  Rng rng(seed);
  VoxelMap m(Eigen::Vector3d(0.5, -1, 0), 0.5, dims);
  for (size_t k = 0; k < m.cell_count(); ++k) m.set_occupied(k, rng.bernoulli(fill));
  return m;
}

// Reference: repeated relaxation over legal 26-neighbour moves until nothing changes.
std::vector<int> reach_from(const VoxelMap& m, size_t start) {
  std::vector<int> r(m.cell_count(), 0);
  r[start] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t k = 0; k < m.cell_count(); ++k) {
      if (!r[k]) continue;
      const Eigen::Vector3i c = m.unlinear(k);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
            if (!m.in_bounds(n) || r[m.linear(n)]) continue;
            // The planners' move rule: every cell of the box spanned by c and n is free.
            bool box_free = true;
            for (int bz = std::min(c.z(), n.z()); bz <= std::max(c.z(), n.z()); ++bz)
              for (int by = std::min(c.y(), n.y()); by <= std::max(c.y(), n.y()); ++by)
                for (int bx = std::min(c.x(), n.x()); bx <= std::max(c.x(), n.x()); ++bx)
                  box_free = box_free && !m.occupied(Eigen::Vector3i(bx, by, bz));
            if (box_free) {
              r[m.linear(n)] = 1;
              changed = true;
            }
          }
    }
  }
  return r;
}

// From every free cell as the start: connected() and the component labels agree with the
// reference on every cell.
TEST(Problems, ConnectedAndComponentsMatchAReference) {
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    const VoxelMap m = random_problem_map(seed, Eigen::Vector3i(7, 6, 4), seed % 2 ? 0.45 : 0.3);
    const auto label = free_components(m);
    for (size_t start = 0; start < m.cell_count(); ++start) {
      if (m.occupied(start)) {
        EXPECT_EQ(label[start], -1);
        continue;
      }
      const auto ref = reach_from(m, start);
      const Eigen::Vector3d a = m.to_center(m.unlinear(start));
      for (size_t k = 0; k < m.cell_count(); ++k) {
        if (m.occupied(k)) continue;
        ASSERT_EQ(label[k] == label[start], ref[k] == 1)
            << "seed " << seed << " start " << start << " cell " << k;
        if (start % 7 == 0) {  // the breadth-first search is slower: a sample of the starts
          ASSERT_EQ(connected(m, a, m.to_center(m.unlinear(k))), ref[k] == 1)
              << "seed " << seed << " start " << start << " cell " << k;
        }
      }
    }
  }
}

// Connections follow the planners' move rule: corner to corner between two blocked cells is not
// a connection (JPS and segment_free refuse it); with a side cell free it is.
TEST(Problems, DiagonalStepsConnectOnlyWithoutCuttingCorners) {
  VoxelMap m(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3i(3, 3, 1));
  // Free cells only at (0,0) and (1,1) and (2,2): joined corner to corner.
  for (size_t k = 0; k < m.cell_count(); ++k) {
    const Eigen::Vector3i i = m.unlinear(k);
    m.set_occupied(k, i.x() != i.y());
  }
  EXPECT_FALSE(connected(m, {0.5, 0.5, 0.5}, {1.5, 1.5, 0.5}));
  EXPECT_NE(free_components(m)[0], free_components(m)[m.linear(Eigen::Vector3i(1, 1, 0))]);
  m.set_occupied(Eigen::Vector3i(1, 0, 0), false);
  m.set_occupied(Eigen::Vector3i(2, 1, 0), false);
  EXPECT_TRUE(connected(m, {0.5, 0.5, 0.5}, {2.5, 2.5, 0.5}));
  const auto label = free_components(m);
  EXPECT_EQ(label[0], label[m.linear(Eigen::Vector3i(2, 2, 0))]);
  m.set_occupied(Eigen::Vector3i(1, 1, 0));  // the sides alone: (1,0) -> (2,1) cuts (1,1)
  EXPECT_FALSE(connected(m, {0.5, 0.5, 0.5}, {2.5, 2.5, 0.5}));
  EXPECT_FALSE(connected(m, {0.5, 0.5, 0.5}, {9, 9, 9}));  // outside the map
}

TEST(Problems, SampledProblemsAreFreeFarApartConnectedAndDeterministic) {
  const VoxelMap map = generate_environment("obstacle", {{"fraction", 0.15}}, 4)->rasterize(0.2);
  const VoxelMap inflated = map.inflated(0.3);
  const auto problems = sample_problems(inflated, map.record, 6, 17, 14.0);
  ASSERT_EQ(problems.size(), 6u);
  for (const auto& p : problems) {
    EXPECT_GE((p.goal - p.start).norm(), 14.0);
    EXPECT_TRUE(inflated.free(p.start));
    EXPECT_TRUE(inflated.free(p.goal));
    EXPECT_TRUE(connected(inflated, p.start, p.goal));
  }
  const auto again = sample_problems(inflated, map.record, 6, 17, 14.0);
  for (size_t i = 0; i < problems.size(); ++i) {
    EXPECT_EQ(problems[i].start, again[i].start);
    EXPECT_EQ(problems[i].goal, again[i].goal);
  }
  EXPECT_NE(sample_problems(inflated, map.record, 1, 18, 14.0)[0].start, problems[0].start);
}

// With a body, start and goal keep the robot radius from every face of the map as well as from
// every obstacle box: the floor is a face, and a start on it leaves the map in flight.
TEST(Problems, TheBodyFitsInsideTheMapAtStartAndGoal) {
  const VoxelMap map = generate_environment("obstacle", {{"fraction", 0.1}}, 5)->rasterize(0.1);
  const VoxelMap inflated = map.inflated(0.3);
  const double radius = 0.2;
  const auto problems = sample_problems(inflated, map.record, 60, 3, 14.0, {&map, radius});
  ASSERT_EQ(problems.size(), 60u);
  const Eigen::Vector3d lo = map.origin(), hi = map.max_corner();
  double nearest_face = 1e9;
  for (const auto& p : problems)
    for (const Eigen::Vector3d& q : {p.start, p.goal}) {
      nearest_face = std::min({nearest_face, (q - lo).minCoeff(), (hi - q).minCoeff()});
      EXPECT_GE(point_clearance(map, q, radius), radius);
    }
  EXPECT_GE(nearest_face, radius);
  // Without a body the whole box is drawn from: some of 60 pairs come closer to a face.
  double nearest_without = 1e9;
  for (const auto& p : sample_problems(inflated, map.record, 60, 3, 14.0))
    for (const Eigen::Vector3d& q : {p.start, p.goal})
      nearest_without = std::min({nearest_without, (q - lo).minCoeff(), (hi - q).minCoeff()});
  EXPECT_LT(nearest_without, radius);
  // A map too small for the body has no problems.
  VoxelMap thin(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(200, 100, 3));
  EXPECT_TRUE(sample_problems(thin, MapRecord{}, 2, 1, 14.0, {&thin, radius}).empty());
}

// The trials' set-up (experiment/map_instance.cpp): the floor inflated as an obstacle by the
// 0.3 m planning inflation, start and goal at least that far above it, so no floor cell blocks
// them; the draws are those of the body radius alone, so problems that already kept 0.3 m are
// unchanged. The other faces keep the radius.
TEST(Problems, StartAndGoalKeepTheWholeInflationFromTheFloor) {
  const VoxelMap map = generate_environment("obstacle", {{"fraction", 0.1}}, 5)->rasterize(0.1);
  const double radius = 0.21, inflation = 0.3;
  const FaceMargins floor = FaceMargins::floor(inflation);
  const VoxelMap inflated = inflated_with_faces(map, inflation, floor);
  const auto problems = sample_problems(inflated, map.record, 60, 3, 14.0, {&map, radius, floor});
  ASSERT_EQ(problems.size(), 60u);
  double lowest = 1e9, nearest_face = 1e9;
  for (const auto& p : problems)
    for (const Eigen::Vector3d& q : {p.start, p.goal}) {
      lowest = std::min(lowest, q.z() - map.origin().z());
      nearest_face = std::min(nearest_face, face_distance(map, q));
      EXPECT_FALSE(inflated.blocked(q)) << q.transpose();
      EXPECT_GE(point_clearance(map, q, radius), radius);
    }
  EXPECT_GE(lowest, inflation);
  EXPECT_GE(nearest_face, radius);
  EXPECT_LT(nearest_face, inflation);  // a side face: only the radius
  // With the body radius alone (on the plain inflation) some of 60 pairs lie between 0.21 and
  // 0.3 m above the floor; most pairs are drawn by both.
  const auto radius_only =
      sample_problems(map.inflated(inflation), map.record, 60, 3, 14.0, {&map, radius});
  double lowest_radius_only = 1e9;
  for (const auto& p : radius_only)
    for (const Eigen::Vector3d& q : {p.start, p.goal})
      lowest_radius_only = std::min(lowest_radius_only, q.z() - map.origin().z());
  EXPECT_LT(lowest_radius_only, inflation);
  EXPECT_GE(lowest_radius_only, radius);
  int shared = 0;
  for (const auto& p : radius_only)
    shared += std::any_of(problems.begin(), problems.end(),
                          [&](const Problem& q) { return p.start == q.start && p.goal == q.goal; });
  EXPECT_GT(shared, 40);
  // A map less than the inflation plus the radius tall has no problems.
  VoxelMap thin(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(200, 100, 5));
  EXPECT_TRUE(sample_problems(thin, MapRecord{}, 2, 1, 14.0, {&thin, radius, floor}).empty());
}

TEST(Problems, MazeGivesItsFixedProblemFirst) {
  auto env = generate_environment("maze", {{"p", 0.1}}, 8);
  const VoxelMap inflated = env->rasterize(0.1).inflated(0.3);
  const auto problems = sample_problems(inflated, env->record, 3, 1, 14.0);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].start, env->record.fixed_problem->start);
  EXPECT_EQ(problems[0].goal, env->record.fixed_problem->goal);
  for (const auto& p : problems) EXPECT_TRUE(connected(inflated, p.start, p.goal));
}

TEST(Problems, ReturnsFewerWhenNoPairQualifies) {
  // A wall splits the map into two 7 m halves: no connected pair is 14 m apart.
  VoxelMap m(Eigen::Vector3d::Zero(), 0.5, Eigen::Vector3i(30, 10, 4));
  for (int y = 0; y < 10; ++y)
    for (int z = 0; z < 4; ++z) m.set_occupied(Eigen::Vector3i(15, y, z));
  EXPECT_TRUE(sample_problems(m, MapRecord{}, 3, 1, 14.0).empty());
  EXPECT_EQ(sample_problems(m, MapRecord{}, 3, 1, 2.0).size(), 3u);
  // A fully blocked map has no problems, not even the fixed one.
  VoxelMap full(Eigen::Vector3d::Zero(), 0.5, Eigen::Vector3i(4, 4, 4));
  full.occupancy().assign(full.cell_count(), 1);
  MapRecord r;
  r.fixed_problem = Problem{{0.2, 0.2, 0.2}, {1.8, 1.8, 1.8}};
  EXPECT_TRUE(sample_problems(full, r, 2, 1, 0.0).empty());
}

}  // namespace
}  // namespace mpb

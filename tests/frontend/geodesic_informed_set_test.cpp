// The geodesic informed set of the sampling front-ends: the free-space ellipsoid, the short
// route's window but not the long one's, and samples that lie in the set.
#include <gtest/gtest.h>

#include "frontend/test_maps.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/frontend/geodesic_informed_set.hpp"

namespace mpb {
namespace {

TEST(GeodesicInformedSet, InFreeSpaceItIsTheProlateEllipsoid) {
  const VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(200, 100, 40));
  const Eigen::Vector3d s(2, 5, 2), g(18, 5, 2);
  const double r = 1.0, factor = 1.2;
  const GeodesicInformedSet set(map, s, g, r, 0.2, factor);
  // Budget 1.2 x 15 m (+ 0.4 m for the cubes): points on the segment are in, 2 m off the middle
  // is in (15.5 m round), far corners are out.
  for (double t : {0.0, 0.25, 0.5, 0.75}) EXPECT_TRUE(set.contains(s + t * (g - s))) << t;
  EXPECT_TRUE(set.contains(Eigen::Vector3d(10, 7, 2)));
  EXPECT_FALSE(set.contains(Eigen::Vector3d(2, 9.9, 3.9)));    // 21 m round, budget 18.4 m
  EXPECT_FALSE(set.contains(Eigen::Vector3d(0.1, 9.9, 3.9)));  // behind the start, far off
  EXPECT_FALSE(set.empty());
}

// A wall across the map with a window near the straight line and one far off: with a tight
// factor the far window's route is not in the set, with a loose one it is.
TEST(GeodesicInformedSet, KeepsTheShortRouteThroughAWall) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(120, 100, 10));
  test::fill_box(map, {60, 0, 0}, {62, 99, 9});
  test::fill_box(map, {60, 10, 0}, {62, 16, 9}, false);  // near window, y = 1.0-1.7 m
  test::fill_box(map, {60, 85, 0}, {62, 92, 9}, false);  // far window, y = 8.5-9.3 m
  const Eigen::Vector3d s(1, 1, 0.5), g(11, 1, 0.5), near(6.1, 1.3, 0.5), far(6.1, 8.9, 0.5);
  const GeodesicInformedSet tight(map, s, g, 0.5, 0.2, 1.3);
  EXPECT_TRUE(tight.contains(near));
  EXPECT_FALSE(tight.contains(far));
  const GeodesicInformedSet loose(map, s, g, 0.5, 0.2, 3.0);
  EXPECT_TRUE(loose.contains(far));
}

TEST(GeodesicInformedSet, SamplesLieInTheSetAndFollowTheirDraws) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(120, 100, 10));
  test::fill_box(map, {60, 0, 0}, {62, 89, 9});
  const GeodesicInformedSet set(map, {1, 1, 0.5}, {11, 1, 0.5}, 0.5, 0.2, 1.5);
  Rng a(3), b(3);
  int found = 0;
  for (int k = 0; k < 200; ++k) {
    const auto p = set.sample([&] { return a.uniform(); });
    const auto q = set.sample([&] { return b.uniform(); });
    ASSERT_EQ(p.has_value(), q.has_value());
    if (!p) continue;
    ++found;
    EXPECT_EQ(*p, *q);
    EXPECT_TRUE(set.contains(*p));
  }
  EXPECT_GT(found, 150);
}

}  // namespace
}  // namespace mpb

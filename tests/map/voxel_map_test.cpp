#include "mpbench/map/voxel_map.hpp"

#include <gtest/gtest.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/map/distance_transform.hpp"

namespace mpb {
namespace {

VoxelMap random_voxel_map(uint64_t seed, Eigen::Vector3i dims, double fill) {
  Rng rng(seed);
  VoxelMap map(Eigen::Vector3d(-1, 2, 0.5), 0.1, dims);
  for (size_t k = 0; k < map.cell_count(); ++k) map.set_occupied(k, rng.bernoulli(fill));
  return map;
}

TEST(VoxelMap, WorldIndexRoundTrip) {
  VoxelMap map = VoxelMap::covering(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 10, 5), 0.1);
  EXPECT_EQ(map.dims(), Eigen::Vector3i(200, 100, 50));
  for (size_t k : {size_t{0}, size_t{12345}, map.cell_count() - 1}) {
    Eigen::Vector3i i = map.unlinear(k);
    EXPECT_EQ(map.linear(i), k);
    EXPECT_EQ(map.to_index(map.to_center(i)), i);
  }
  EXPECT_TRUE(map.blocked(Eigen::Vector3d(-0.01, 1, 1)));  // outside counts as blocked
  EXPECT_FALSE(map.blocked(Eigen::Vector3d(0.01, 1, 1)));
}

TEST(VoxelMap, SegmentQueryFindsAThinWall) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(20, 20, 20));
  for (int y = 0; y < 20; ++y)
    for (int z = 0; z < 20; ++z) map.set_occupied(Eigen::Vector3i(10, y, z));
  EXPECT_FALSE(
      map.segment_free(Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(1.95, 1.9, 1.7)));
  EXPECT_TRUE(map.segment_free(Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(0.95, 1.9, 1.7)));
  // A diagonal that only grazes the wall's corner cell still hits it.
  EXPECT_FALSE(
      map.segment_free(Eigen::Vector3d(0.95, 0.05, 0.05), Eigen::Vector3d(1.15, 0.25, 0.05)));
}

TEST(DistanceTransform, MatchesBruteForceOnRandomGrids) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    VoxelMap map = random_voxel_map(seed, Eigen::Vector3i(7, 5, 6), 0.05);
    auto d2 = squared_distance_transform(map.occupancy(), map.dims());
    for (size_t k = 0; k < map.cell_count(); ++k) {
      Eigen::Vector3i a = map.unlinear(k);
      double best = std::numeric_limits<double>::infinity();
      for (size_t m = 0; m < map.cell_count(); ++m)
        if (map.occupied(m)) best = std::min(best, double((map.unlinear(m) - a).squaredNorm()));
      EXPECT_EQ(d2[k], best) << "seed " << seed << " cell " << k;
    }
  }
}

TEST(VoxelMap, InflationEqualsBruteForceBallTest) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    VoxelMap map = random_voxel_map(seed, Eigen::Vector3i(12, 9, 7), 0.02);
    const double radius = 0.1 + 0.05 * static_cast<double>(seed % 4);
    VoxelMap inflated = map.inflated(radius);
    for (size_t k = 0; k < map.cell_count(); ++k) {
      bool expect = false;
      for (size_t m = 0; m < map.cell_count() && !expect; ++m)
        expect = map.occupied(m) &&
                 (map.to_center(map.unlinear(m)) - map.to_center(map.unlinear(k))).norm() <=
                     radius + 1e-9;
      EXPECT_EQ(inflated.occupied(k), expect) << "seed " << seed << " cell " << k;
    }
  }
}

// Radii exactly on lattice distances (sqrt 2, sqrt 5 cells) and beyond the windowed method's
// reach, so both inflation paths are checked against the brute-force ball test.
TEST(VoxelMap, InflationEqualsBruteForceAtLatticeAndLargeRadii) {
  const double res = 0.1;
  for (double r_cells : {1.0, std::sqrt(2.0), std::sqrt(5.0), 3.0, 12.5, 14.0}) {
    VoxelMap map =
        random_voxel_map(static_cast<uint64_t>(r_cells * 100), Eigen::Vector3i(31, 17, 9), 0.002);
    map.set_occupied(Eigen::Vector3i(15, 8, 4));
    const double radius = r_cells * res;
    const VoxelMap inflated = map.inflated(radius);
    std::vector<Eigen::Vector3i> occupied;
    for (size_t m = 0; m < map.cell_count(); ++m)
      if (map.occupied(m)) occupied.push_back(map.unlinear(m));
    for (size_t k = 0; k < map.cell_count(); ++k) {
      const Eigen::Vector3i c = map.unlinear(k);
      bool expect = false;
      for (const auto& o : occupied)
        expect = expect || double((o - c).squaredNorm()) <= r_cells * r_cells + 1e-9;
      ASSERT_EQ(inflated.occupied(k), expect) << "r " << r_cells << " cell " << c.transpose();
    }
  }
}

}  // namespace
}  // namespace mpb

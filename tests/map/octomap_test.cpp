#include "mpbench/map/octomap_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include "map/real_scans.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/scan.hpp"

namespace mpb {
namespace {

// An 8 x 8 x 8 block of finest 0.05 m voxels aligned to the octree's 0.4 m grid: pruning makes
// it one leaf of 0.4 m.
void fill_block(octomap::OcTree& tree, const Eigen::Vector3d& lo, int n, bool occupied) {
  const double r = tree.getResolution();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        tree.updateNode(octomap::point3d(lo.x() + (i + 0.5) * r, lo.y() + (j + 0.5) * r,
                                         lo.z() + (k + 0.5) * r),
                        occupied);
}

std::string as_bt(octomap::OcTree& tree) {
  std::ostringstream out;
  tree.writeBinary(out);
  return out.str();
}

std::string as_ot(const octomap::AbstractOcTree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

TEST(Octomap, ACoarseLeafFillsEveryCellItCovers) {
  octomap::OcTree tree(0.05);
  fill_block(tree, {0.8, 0.8, 0.8}, 16, true);  // 0.8 m cube: one pruned leaf of 0.8 m
  tree.updateInnerOccupancy();
  tree.prune();
  auto scan = read_octomap(as_bt(tree), "bt");
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  ASSERT_EQ(scan->boxes.occupied.size(), 1u);
  EXPECT_NEAR(scan->boxes.occupied[0].sizes().x(), 0.8, 1e-9);
  // On a 0.1 m grid from the origin the leaf covers 8 x 8 x 8 cells: every one is occupied and
  // no other.
  const VoxelMap aligned = rasterize_boxes(scan->boxes, {0, 0, 0}, {2.4, 2.4, 2.4}, 0.1);
  EXPECT_EQ(aligned.occupied_count(), 512u);
  for (int i = 8; i < 16; ++i)
    for (int j = 8; j < 16; ++j)
      for (int k = 8; k < 16; ++k) ASSERT_TRUE(aligned.occupied(Eigen::Vector3i(i, j, k)));
  // Shifted by half a cell, the leaf reaches into 9 cells per axis.
  const VoxelMap shifted = rasterize_boxes(scan->boxes, {0.05, 0.05, 0.05}, {2.4, 2.4, 2.4}, 0.1);
  EXPECT_EQ(shifted.occupied_count(), 9u * 9u * 9u);
  // On a 0.5 m grid [0.8, 1.6] reaches into cells 1, 2 and 3 of each axis.
  const VoxelMap coarse = rasterize_boxes(scan->boxes, {0, 0, 0}, {2.5, 2.5, 2.5}, 0.5);
  EXPECT_EQ(coarse.occupied_count(), 27u);
  // A finest leaf smaller than the cell still occupies the cell it lies in.
  octomap::OcTree fine(0.05);
  fine.updateNode(octomap::point3d(0.325f, 0.125f, 0.025f), true);
  auto one = read_octomap(as_bt(fine), "bt");
  ASSERT_TRUE(one.ok());
  const VoxelMap single = rasterize_boxes(one->boxes, {0, 0, 0}, {1, 1, 1}, 0.1);
  EXPECT_EQ(single.occupied_count(), 1u);
  EXPECT_TRUE(single.occupied(Eigen::Vector3i(3, 1, 0)));
}

// liboctomap as Debian builds it prints "Reading octree type ..." from readBinary and
// AbstractOcTree::read; reading a tree must print nothing into the CLI's or server's output.
TEST(Octomap, ReadingPrintsNothing) {
  octomap::OcTree tree(0.1);
  fill_block(tree, {0.2, 0.2, 0.2}, 4, true);
  octomap::ColorOcTree color(0.1);
  color.updateNode(octomap::point3d(0.15f, 0.15f, 0.15f), true);
  const std::string bt = as_bt(tree), ot = as_ot(tree), color_ot = as_ot(color);
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const bool read = read_octomap(bt, "bt").ok() && read_octomap(ot, "ot").ok() &&
                    read_octomap(color_ot, "ot").ok();
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(read);
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(Octomap, FullFormatReadsTheSameLeavesAndKeepsFreeSpace) {
  octomap::ColorOcTree tree(0.1);
  for (int i = 0; i < 20; ++i)
    tree.updateNode(octomap::point3d(0.05f + 0.1f * i, 0.05f, 0.05f), i % 3 != 0);
  auto scan = read_octomap(as_ot(tree), "ot");
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  EXPECT_EQ(scan->tree_type, "ColorOcTree");
  EXPECT_EQ(scan->boxes.occupied.size(), 13u);  // i % 3 != 0 for i < 20
  EXPECT_EQ(scan->boxes.known_free.size(), 7u);
  EXPECT_NEAR(scan->free_m3, 7 * 1e-3, 1e-9);
  // Unknown space as occupied: of a 2 x 0.1 x 0.1 m row, only the 7 free cells stay free.
  BoxSet conservative = scan->boxes;
  conservative.unknown_is_occupied = true;
  const VoxelMap grid = rasterize_boxes(conservative, {0, 0, 0}, {2, 0.3, 0.1}, 0.1);
  EXPECT_EQ(grid.occupied_count(), 60u - 7u);
  EXPECT_FALSE(grid.occupied(Eigen::Vector3i(0, 0, 0)));
  EXPECT_TRUE(grid.occupied(Eigen::Vector3i(1, 0, 0)));
  EXPECT_TRUE(grid.occupied(Eigen::Vector3i(0, 1, 0)));  // unknown
}

// A rotated box against dense sampling: every cell the sampling puts inside is occupied, and
// every occupied cell has a sample within 1/40 of a cell of the box.
TEST(Octomap, YawedBoxesRasteriseByOverlap) {
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    BoxSet set;
    const Eigen::Vector3d lo(rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5), 0.2);
    set.occupied.push_back(Eigen::AlignedBox3d(
        lo, lo + Eigen::Vector3d(rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0), 0.3)));
    set = set.moved(rng.uniform(0, 2 * M_PI), Eigen::Vector3d(1.5, 1.5, 0));
    const double res = 0.1;
    const VoxelMap grid = rasterize_boxes(set, {0, 0, 0}, {5, 5, 1}, res);
    const Eigen::Matrix2d r = Eigen::Rotation2Dd(set.yaw).toRotationMatrix();
    auto inside = [&](const Eigen::Vector2d& q, double margin) {
      const Eigen::Vector2d local = r.transpose() * (q - set.translation.head<2>());
      const auto& b = set.occupied[0];
      return local.x() > b.min().x() - margin && local.x() < b.max().x() + margin &&
             local.y() > b.min().y() - margin && local.y() < b.max().y() + margin;
    };
    for (int i = 0; i < grid.dims().x(); ++i)
      for (int j = 0; j < grid.dims().y(); ++j) {
        bool sampled = false, near = false;
        for (int a = 0; a < 20; ++a)
          for (int b = 0; b < 20; ++b) {
            const Eigen::Vector2d q((i + (a + 0.5) / 20) * res, (j + (b + 0.5) / 20) * res);
            sampled = sampled || inside(q, 0);
            near = near || inside(q, res / 40 + res / 20);
          }
        const bool occ = grid.occupied(Eigen::Vector3i(i, j, 3));
        if (sampled) {
          ASSERT_TRUE(occ) << "cell " << i << "," << j << " trial " << trial;
        }
        if (occ) {
          ASSERT_TRUE(near) << "cell " << i << "," << j << " trial " << trial;
        }
        EXPECT_FALSE(grid.occupied(Eigen::Vector3i(i, j, 0)));  // z below the box
      }
  }
}

TEST(Octomap, MalformedFilesAreRefusedNeverRead) {
  octomap::OcTree tree(0.05);
  fill_block(tree, {0, 0, 0}, 4, true);
  fill_block(tree, {0.4, 0, 0}, 2, false);
  const std::string bt = as_bt(tree), ot = as_ot(tree);
  ASSERT_TRUE(read_octomap(bt, "bt").ok());
  ASSERT_TRUE(read_octomap(ot, "ot").ok());
  // Every truncation inside the node data is refused (liboctomap would read past the end).
  const size_t data = bt.find("data\n") + 5;
  for (size_t n = 0; n < bt.size(); ++n) {
    auto cut = read_octomap(std::string_view(bt).substr(0, n), "bt");
    if (n > data) {
      EXPECT_FALSE(cut.ok()) << "cut to " << n << " of " << bt.size();
    }
  }
  const size_t ot_data = ot.find("data\n") + 5;
  for (size_t n = ot_data + 1; n < ot.size(); ++n)
    EXPECT_FALSE(read_octomap(std::string_view(ot).substr(0, n), "ot").ok()) << n;
  // Inner nodes all the way down: refused at the tree depth, not a stack overflow.
  std::string deep = bt.substr(0, data) + std::string(64, '\xFF');
  auto refused = read_octomap(deep, "bt");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("deeper"), std::string::npos);
  EXPECT_FALSE(read_octomap("# Octomap OcTree binary file\nres -1\ndata\n", "bt").ok());
  EXPECT_FALSE(
      read_octomap("# Octomap OcTree file\nid CountingOcTree\nres 0.1\ndata\n", "ot").ok());
  EXPECT_FALSE(read_octomap("PCD garbage", "bt").ok());
}

// geb079.bt: OctoMap's example scan of a building (liboctomap-dev), 0.08 m leaves.
TEST(Octomap, RealBuildingScan) {
  auto scan = read_scan_file(test::real_scan("geb079.bt"));
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  const auto& boxes = std::get<BoxSet>(scan->geometry);
  EXPECT_GT(boxes.occupied.size(), 10000u);
  EXPECT_EQ(scan->info["octree_resolution"], 0.08);
  EXPECT_GT(scan->info["free_m3"].get<double>(), 0.0);
  bool coarse = false;
  for (const auto& b : boxes.occupied) {
    // Leaves are the finest size times a power of two.
    const double k = std::log2(b.sizes().x() / 0.08);
    ASSERT_NEAR(k, std::round(k), 1e-6);
    coarse = coarse || b.sizes().x() > 0.1;
  }
  EXPECT_TRUE(coarse) << "the real scan should hold pruned leaves larger than a cell";
  auto env = environment_from_scan(*scan, std::nullopt);
  ASSERT_TRUE(env.ok()) << env.error().message;
  const VoxelMap grid = env->rasterize(0.1);
  // Every cell a coarse leaf covers is occupied.
  for (const auto& b : boxes.occupied) {
    if (b.sizes().x() <= 0.1) continue;
    const Eigen::Vector3d inner = b.min() + Eigen::Vector3d::Constant(0.05);
    for (double x = inner.x(); x < b.max().x(); x += 0.1)
      for (double y = inner.y(); y < b.max().y(); y += 0.1)
        for (double z = inner.z(); z < b.max().z(); z += 0.1)
          ASSERT_TRUE(grid.occupied(grid.to_index(Eigen::Vector3d(x, y, z))));
  }
}

}  // namespace
}  // namespace mpb

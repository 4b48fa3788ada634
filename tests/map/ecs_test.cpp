#include "mpbench/map/ecs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

VoxelMap grid(int nx, int ny, int nz, double res = 0.2) {
  return VoxelMap(Eigen::Vector3d(1.5, -2.0, 0.25), res, Eigen::Vector3i(nx, ny, nz));
}

template <typename F>
void fill(VoxelMap& m, F&& pred) {
  for (size_t k = 0; k < m.cell_count(); ++k) m.set_occupied(k, pred(m.unlinear(k)));
}

TEST(Ecs, EmptyMapHasZeroClutterAndStructure) {
  const Ecs e = compute_ecs(grid(4, 4, 4));
  EXPECT_EQ(e.density, 0);
  EXPECT_EQ(e.clutter, 0);
  EXPECT_EQ(e.structure, 0);
  EXPECT_EQ(e.cells, 64u);
  EXPECT_EQ(e.occupied, 0u);
  EXPECT_DOUBLE_EQ(e.radius, 0.2);
}

TEST(Ecs, OneVoxelInTheMiddle) {
  VoxelMap m = grid(3, 3, 3);
  m.set_occupied(Eigen::Vector3i(1, 1, 1));
  const Ecs e = compute_ecs(m);
  EXPECT_DOUBLE_EQ(e.density, 1.0 / 27);
  // The farthest free centres are the corners, sqrt(3) cells away: clutter = 1 / sqrt(3).
  EXPECT_DOUBLE_EQ(e.clutter, 1 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(e.structure, 1.0);
}

TEST(Ecs, OneVoxelFillingTheMap) {
  VoxelMap m = grid(1, 1, 1);
  m.set_occupied(size_t{0});
  const Ecs e = compute_ecs(m);
  EXPECT_EQ(e.density, 1.0);
  EXPECT_EQ(e.clutter, 1.0);    // no free cell: as cluttered as it gets
  EXPECT_EQ(e.structure, 0.0);  // out-of-box neighbours are not free space
}

TEST(Ecs, SolidCube) {
  VoxelMap m = grid(5, 5, 5);
  fill(m,
       [](const Eigen::Vector3i& i) { return (i.array() >= 1).all() && (i.array() <= 3).all(); });
  const Ecs e = compute_ecs(m);
  EXPECT_DOUBLE_EQ(e.density, 27.0 / 125);
  EXPECT_DOUBLE_EQ(e.structure, 26.0 / 27);         // all but the centre cell touch free space
  EXPECT_DOUBLE_EQ(e.clutter, 1 / std::sqrt(3.0));  // map corner to the cube's corner
}

TEST(Ecs, HollowBoxInsideTheMap) {
  VoxelMap m = grid(7, 7, 7);
  fill(m, [](const Eigen::Vector3i& i) {
    const bool in = (i.array() >= 1).all() && (i.array() <= 5).all();
    const bool shell = (i.array() == 1).any() || (i.array() == 5).any();
    return in && shell;
  });
  const Ecs e = compute_ecs(m);
  EXPECT_EQ(e.occupied, 98u);
  EXPECT_DOUBLE_EQ(e.density, 98.0 / 343);
  EXPECT_DOUBLE_EQ(e.structure, 1.0);
  EXPECT_DOUBLE_EQ(e.clutter, 0.5);  // the cavity's centre is 2 cells from the walls
}

TEST(Ecs, HollowBoxFillingTheMapCountsOnlyInwardFaces) {
  VoxelMap m = grid(5, 5, 5);
  fill(m,
       [](const Eigen::Vector3i& i) { return (i.array() == 0).any() || (i.array() == 4).any(); });
  const Ecs e = compute_ecs(m);
  EXPECT_EQ(e.occupied, 98u);
  // Only the 3 x 3 middle of each face touches the cavity; edges and corners touch only other
  // shell cells and the outside of the box, which is not free space.
  EXPECT_DOUBLE_EQ(e.structure, 54.0 / 98);
  EXPECT_DOUBLE_EQ(e.clutter, 0.5);
}

TEST(Ecs, WallAcrossTheMapIgnoresTheBoxFaces) {
  VoxelMap m = grid(10, 4, 3);
  fill(m, [](const Eigen::Vector3i& i) { return i.x() == 3; });
  const Ecs e = compute_ecs(m);
  EXPECT_DOUBLE_EQ(e.density, 0.1);
  EXPECT_DOUBLE_EQ(e.structure, 1.0);
  // Cells at x = 9 are 6 cells from the wall; the box face at x = 10 is no obstacle.
  EXPECT_DOUBLE_EQ(e.clutter, 1.0 / 6);
}

TEST(Ecs, ClutterIsScaleFree) {
  VoxelMap a = grid(10, 4, 3, 0.2), b = grid(10, 4, 3, 0.5);
  fill(a, [](const Eigen::Vector3i& i) { return i.x() == 3; });
  b.occupancy() = a.occupancy();
  EXPECT_DOUBLE_EQ(compute_ecs(a).clutter, compute_ecs(b).clutter);
  EXPECT_DOUBLE_EQ(compute_ecs(b).radius, 0.5);
}

VoxelMap random_grid(uint64_t seed, const Eigen::Vector3i& dims, double fill_p) {
  Rng rng(seed);
  VoxelMap m(Eigen::Vector3d::Zero(), 0.2, dims);
  for (size_t k = 0; k < m.cell_count(); ++k) m.set_occupied(k, rng.bernoulli(fill_p));
  return m;
}

// Rotates the grid by 90 degrees about z: (x, y, z) -> (ny - 1 - y, x, z).
VoxelMap rotate_z(const VoxelMap& m) {
  const Eigen::Vector3i d = m.dims();
  VoxelMap r(Eigen::Vector3d(-7, 3, 1), m.resolution(), Eigen::Vector3i(d.y(), d.x(), d.z()));
  for (size_t k = 0; k < m.cell_count(); ++k) {
    const Eigen::Vector3i i = m.unlinear(k);
    r.set_occupied(Eigen::Vector3i(d.y() - 1 - i.y(), i.x(), i.z()), m.occupied(k));
  }
  return r;
}

// Rotates by 90 degrees about x: (x, y, z) -> (x, nz - 1 - z, y).
VoxelMap rotate_x(const VoxelMap& m) {
  const Eigen::Vector3i d = m.dims();
  VoxelMap r(m.origin(), m.resolution(), Eigen::Vector3i(d.x(), d.z(), d.y()));
  for (size_t k = 0; k < m.cell_count(); ++k) {
    const Eigen::Vector3i i = m.unlinear(k);
    r.set_occupied(Eigen::Vector3i(i.x(), d.z() - 1 - i.z(), i.y()), m.occupied(k));
  }
  return r;
}

void expect_same_ecs(const Ecs& a, const Ecs& b, const std::string& what) {
  EXPECT_EQ(a.occupied, b.occupied) << what;
  EXPECT_EQ(a.cells, b.cells) << what;
  EXPECT_DOUBLE_EQ(a.density, b.density) << what;
  EXPECT_DOUBLE_EQ(a.clutter, b.clutter) << what;
  EXPECT_DOUBLE_EQ(a.structure, b.structure) << what;
}

TEST(Ecs, InvariantUnderTranslationAndRightAngleRotations) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const VoxelMap m = random_grid(seed, Eigen::Vector3i(9, 6, 4), 0.08);
    const Ecs base = compute_ecs(m);
    ASSERT_GT(base.occupied, 0u);
    VoxelMap moved(Eigen::Vector3d(123.4, -56.7, 8.9), m.resolution(), m.dims());
    moved.occupancy() = m.occupancy();
    expect_same_ecs(base, compute_ecs(moved), "translated");
    VoxelMap r = m;
    for (int turn = 1; turn <= 4; ++turn) {
      r = rotate_z(r);
      expect_same_ecs(base, compute_ecs(r), "rotz x" + std::to_string(turn));
    }
    expect_same_ecs(base, compute_ecs(rotate_x(m)), "rotx");
    expect_same_ecs(base, compute_ecs(rotate_x(rotate_z(m))), "rotz rotx");
  }
}

TEST(Ecs, ClutterAndStructureMatchBruteForceOn50RandomGrids) {
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    Rng shape(seed * 7919);
    const Eigen::Vector3i dims(static_cast<int>(shape.uniform_int(1, 8)),
                               static_cast<int>(shape.uniform_int(1, 8)),
                               static_cast<int>(shape.uniform_int(1, 6)));
    const VoxelMap m = random_grid(seed, dims, shape.uniform(0.0, 0.3));
    double max_min = 0;
    size_t occupied = 0, surface = 0;
    for (size_t a = 0; a < m.cell_count(); ++a) {
      const Eigen::Vector3i ia = m.unlinear(a);
      if (m.occupied(a)) {
        ++occupied;
        bool exposed = false;
        for (int axis = 0; axis < 3; ++axis)
          for (int s : {-1, 1}) {
            Eigen::Vector3i n = ia;
            n[axis] += s;
            exposed = exposed || (m.in_bounds(n) && !m.occupied(n));
          }
        surface += exposed;
        continue;
      }
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t b = 0; b < m.cell_count(); ++b)
        if (m.occupied(b))
          nearest = std::min(nearest, (m.to_center(m.unlinear(b)) - m.to_center(ia)).norm());
      if (std::isfinite(nearest)) max_min = std::max(max_min, nearest);
    }
    const Ecs e = compute_ecs(m);
    const double clutter = occupied == 0                ? 0.0
                           : occupied == m.cell_count() ? 1.0
                                                        : m.resolution() / max_min;
    EXPECT_NEAR(e.clutter, clutter, 1e-12) << "seed " << seed;
    EXPECT_EQ(e.occupied, occupied);
    EXPECT_DOUBLE_EQ(e.structure, occupied ? double(surface) / double(occupied) : 0.0)
        << "seed " << seed;
  }
}

TEST(Ecs, JsonHasEveryField) {
  VoxelMap m = grid(3, 3, 3);
  m.set_occupied(Eigen::Vector3i(1, 1, 1));
  const nlohmann::json j = to_json(compute_ecs(m));
  for (const char* key : {"density", "clutter", "structure", "radius", "cells", "occupied"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["cells"], 27);
  EXPECT_EQ(j["occupied"], 1);
}

}  // namespace
}  // namespace mpb

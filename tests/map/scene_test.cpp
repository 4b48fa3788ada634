#include "mpbench/map/scene.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

Eigen::Matrix3d some_rotation(double a, double b) {
  return (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(b, Eigen::Vector3d(1, 1, 0).normalized()))
      .toRotationMatrix();
}

Scene one_of_each() {
  Scene s;
  WallBox box;
  box.center = {1.0, 1.0, 1.0};
  box.rotation = some_rotation(0.3, 0.2);
  box.half_extents = {0.5, 0.2, 0.4};
  Cylinder cyl;
  cyl.center = {2.5, 1.2, 0.8};
  cyl.rotation = some_rotation(1.0, 0.7);
  cyl.radius = 0.35;
  cyl.half_height = 0.6;
  Ellipsoid ell;
  ell.center = {1.2, 2.6, 1.5};
  ell.rotation = some_rotation(-0.4, 1.1);
  ell.semi_axes = {0.7, 0.3, 0.2};
  Ring ring;
  ring.center = {2.8, 2.8, 1.5};
  ring.rotation = some_rotation(0.9, std::numbers::pi / 2);
  ring.major_radius = 0.6;
  ring.minor_radius = 0.12;
  Gate gate;
  gate.center = {0.6, 3.3, 1.0};
  gate.rotation = yaw_rotation(0.5);
  gate.half_width = 0.5;
  gate.half_height = 0.6;
  gate.half_depth = 0.1;
  gate.bar = 0.15;
  ConvexPolytope tetra;  // x, y, z >= 0 shifted to (2, 0.2, 1.8), x + y + z <= 0.8
  tetra.A.resize(4, 3);
  tetra.A << -1, 0, 0, 0, -1, 0, 0, 0, -1, 1, 1, 1;
  const Eigen::Vector3d o(2.0, 0.2, 1.8);
  tetra.b.resize(4);
  tetra.b << -o.x(), -o.y(), -o.z(), o.sum() + 0.8;
  tetra.box = Eigen::AlignedBox3d(o, o + Eigen::Vector3d::Constant(0.8));
  s.primitives = {box, cyl, ell, ring, gate, tetra};
  return s;
}

TEST(Scene, RasterisationEqualsTestingEveryCellCentre) {
  const Scene scene = one_of_each();
  for (double res : {0.2, 0.1, 0.07}) {
    const Eigen::Vector3d origin(-0.05, 0.03, 0.0), size(3.6, 3.9, 2.6);
    const VoxelMap map = rasterize(scene, origin, size, res);
    size_t occupied = 0;
    for (size_t k = 0; k < map.cell_count(); ++k) {
      const Eigen::Vector3d c = map.to_center(map.unlinear(k));
      bool inside = false;
      for (const auto& p : scene.primitives) inside = inside || primitive_contains(p, c);
      ASSERT_EQ(map.occupied(k), inside) << "res " << res << " at " << c.transpose();
      occupied += inside;
    }
    EXPECT_GT(occupied, 0u);
  }
}

TEST(Scene, BoundsContainEveryInsidePoint) {
  const Scene scene = one_of_each();
  Rng rng(4);
  for (const auto& p : scene.primitives) {
    const Eigen::AlignedBox3d box = primitive_bounds(p);
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.3);
    int inside = 0;
    for (int n = 0; n < 20000; ++n) {
      const Eigen::Vector3d q = rng.uniform_in_box(box.min() - margin, box.max() + margin);
      if (!primitive_contains(p, q)) continue;
      ++inside;
      ASSERT_TRUE(box.exteriorDistance(q) < 1e-12) << "primitive " << p.index();
    }
    EXPECT_GT(inside, 100) << "primitive " << p.index();
  }
}

TEST(Scene, HandCheckedMemberships) {
  Ring ring;  // normal along z
  ring.major_radius = 1.0;
  ring.minor_radius = 0.2;
  EXPECT_TRUE(ring.contains({1.0, 0, 0}));
  EXPECT_TRUE(ring.contains({0, -1.15, 0.1}));
  EXPECT_FALSE(ring.contains({0, 0, 0}));  // the hole
  EXPECT_FALSE(ring.contains({1.0, 0, 0.25}));
  Gate gate;  // 2 m wide, 2 m tall, bars 0.2 m
  gate.half_width = 1;
  gate.half_height = 1;
  gate.half_depth = 0.1;
  gate.bar = 0.2;
  EXPECT_FALSE(gate.contains({0, 0, 0}));       // fly through the opening
  EXPECT_TRUE(gate.contains({0.9, 0, 0}));      // a side bar
  EXPECT_TRUE(gate.contains({0, 0.05, -0.9}));  // the bottom bar
  EXPECT_FALSE(gate.contains({0.9, 0.2, 0}));   // behind the gate
  // Box faces are half-open: the low face belongs to the box, the high face does not, so a wall
  // centred on a grid line covers exactly thickness / resolution cells.
  WallBox wall;
  wall.center = {2.0, 0, 0};
  wall.half_extents = {0.1, 1, 1};
  EXPECT_TRUE(wall.contains({1.9, 0, 0}));
  EXPECT_FALSE(wall.contains({2.1, 0, 0}));
  const VoxelMap m =
      rasterize(Scene{{wall}}, Eigen::Vector3d(0, -1, -1), Eigen::Vector3d(4, 2, 2), 0.2);
  EXPECT_EQ(m.occupied_count(), 10u * 10u);
}

}  // namespace
}  // namespace mpb

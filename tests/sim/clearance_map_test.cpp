#include "mpbench/sim/clearance_map.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/sim/metrics.hpp"
#include "sim/test_trajectories.hpp"

namespace mpb {
namespace {

using testing_traj::rest_to_rest_quintic;

// 3 x 2 x 2 m at 0.1 m with a one-voxel wall filling x in [1.0, 1.1).
VoxelMap wall_map() {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(30, 20, 20));
  for (int y = 0; y < 20; ++y)
    for (int z = 0; z < 20; ++z) map.set_occupied(Eigen::Vector3i(10, y, z));
  return map;
}

double brute_force_clearance(const VoxelMap& map, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < map.cell_count(); ++k) {
    if (!map.occupied(k)) continue;
    const Eigen::Vector3d lo = map.to_center(map.unlinear(k)).array() - map.resolution() / 2;
    const Eigen::Vector3d hi = lo.array() + map.resolution();
    best = std::min(best, (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm());
  }
  // The floor is an obstacle too.
  best = std::min(best, p.z() - map.origin().z());
  return best;
}

TEST(ClearanceMap, IsExactBelowTheHorizonAndALowerBoundAbove) {
  Rng rng(7);
  VoxelMap map(Eigen::Vector3d(-1, 0.5, 0), 0.1, Eigen::Vector3i(30, 24, 20));
  for (size_t k = 0; k < map.cell_count(); ++k) map.set_occupied(k, rng.bernoulli(0.003));
  const ClearanceMap cm(map);
  const double horizon = 0.25;
  int exact = 0, bounded = 0;
  for (int n = 0; n < 400; ++n) {
    const Eigen::Vector3d p =
        map.origin() +
        Eigen::Vector3d(rng.uniform(0, 3.0), rng.uniform(0, 2.4), rng.uniform(0, 2.0));
    const double truth = brute_force_clearance(map, p), got = cm.clearance(p, horizon);
    if (truth < horizon) {
      EXPECT_NEAR(got, truth, 1e-12) << p.transpose();
      ++exact;
    } else {
      EXPECT_GE(got, horizon);
      EXPECT_LE(got, truth + 1e-12);
      ++bounded;
    }
  }
  EXPECT_GT(exact, 20);  // the comparisons above really ran on both branches
  EXPECT_GT(bounded, 20);
  EXPECT_EQ(cm.clearance(Eigen::Vector3d(-1.01, 1, 0.5), horizon), 0);  // outside the map
}

TEST(ClearanceMap, FindsAThinWallCrossedBetweenTimeSamples) {
  const ClearanceMap cm(wall_map());
  // 2.8 m in 0.2 s: peak 26 m/s, 0.26 m per 0.01 s, so fixed-time sampling could jump the
  // 0.1 m wall; the 0.05 m spatial step cannot. Radius 1 mm: only the wall itself collides.
  const Trajectory dash =
      rest_to_rest_quintic(Eigen::Vector3d(0.1, 1, 1), Eigen::Vector3d::UnitX(), 2.8, 0.2);
  const CollisionReport r = cm.check(dash, 0.001, 0.05);
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.min_clearance_m, 0);
  EXPECT_GT(r.samples, 2.8 / 0.05);
  // t_first lies where the centre is within a step of the wall's near face.
  const double x_first = dash.position(r.t_first).x();
  EXPECT_GE(x_first, 1.0 - 0.001 - 0.05);
  EXPECT_LE(x_first, 1.1);
  // The step adapts to the speed: a longer max step takes fewer samples.
  const CollisionReport coarse = cm.check(dash, 0.001, 0.5);
  EXPECT_LT(coarse.samples, r.samples / 5);
}

TEST(ClearanceMap, AcceptsAPathJustOutsideTheRadiusAndRejectsOneJustInside) {
  const ClearanceMap cm(wall_map());
  const double radius = 0.2;
  // Parallel to the wall's far face (x = 1.1) at 0.21 m and at 0.19 m.
  const Trajectory clear =
      rest_to_rest_quintic(Eigen::Vector3d(1.31, 0.3, 1), Eigen::Vector3d::UnitY(), 1.4, 2);
  const CollisionReport ok = cm.check(clear, radius);
  EXPECT_FALSE(ok.collision);
  EXPECT_NEAR(ok.min_clearance_m, 0.21, 1e-9);
  EXPECT_EQ(ok.t_first, -1);
  const Trajectory close =
      rest_to_rest_quintic(Eigen::Vector3d(1.29, 0.3, 1), Eigen::Vector3d::UnitY(), 1.4, 2);
  const CollisionReport hit = check_collision(close, wall_map(), radius);
  EXPECT_TRUE(hit.collision);
  EXPECT_NEAR(hit.min_clearance_m, 0.19, 1e-9);
  EXPECT_EQ(hit.t_first, 0);
}

TEST(ClearanceMap, LeavingTheMapIsACollision) {
  const ClearanceMap cm(VoxelMap(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(20, 20, 20)));
  // Up through the ceiling (z = 2): the ceiling is where the map ends, not an obstacle, so the
  // sample collides when the centre leaves the map.
  const Trajectory out =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d::UnitZ(), 1.5, 2);
  const CollisionReport r = cm.check(out, 0.2);
  EXPECT_TRUE(r.collision);
  EXPECT_NEAR(out.position(r.t_first).z(), 2.0, 0.05);
  // Inside an empty map: no collision, the clearance is the height above the floor (1 m).
  const Trajectory in =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d::UnitZ(), 0.5, 2);
  const CollisionReport fine = cm.check(in, 0.2);
  EXPECT_FALSE(fine.collision);
  EXPECT_NEAR(fine.min_clearance_m, 1.0, 1e-12);
  // Without the floor as an obstacle the clearance is capped at the diagonal, as before.
  const ClearanceMap no_floor(VoxelMap(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(20, 20, 20)),
                              false);
  EXPECT_NEAR(no_floor.check(in, 0.2).min_clearance_m, std::sqrt(12.0), 1e-12);
}

// A quadrotor whose body overlaps the floor has crashed, wherever its centre is: a body of radius
// 0.3 m flying 1 cm above the floor collides from the first sample; at 0.31 m it does not.
TEST(ClearanceMap, ABodyOneCentimetreAboveTheFloorCollides) {
  const VoxelMap empty(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(60, 30, 20));
  const ClearanceMap cm(empty);
  const Trajectory skim =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1.5, 0.01), Eigen::Vector3d::UnitX(), 4, 3);
  const CollisionReport hit = cm.check(skim, 0.3);
  EXPECT_TRUE(hit.collision);
  EXPECT_EQ(hit.t_first, 0);
  EXPECT_NEAR(hit.min_clearance_m, 0.01, 1e-12);
  const Trajectory above =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1.5, 0.31), Eigen::Vector3d::UnitX(), 4, 3);
  const CollisionReport clear = cm.check(above, 0.3);
  EXPECT_FALSE(clear.collision);
  EXPECT_NEAR(clear.min_clearance_m, 0.31, 1e-12);
  // Side faces are where the map ends: a body that overlaps one does not collide.
  const Trajectory by_the_side =
      rest_to_rest_quintic(Eigen::Vector3d(1, 0.01, 1), Eigen::Vector3d::UnitX(), 4, 3);
  EXPECT_FALSE(cm.check(by_the_side, 0.3).collision);
  // Nor does the floor without the rule (the check before session 5).
  EXPECT_FALSE(ClearanceMap(empty, false).check(skim, 0.3).collision);
  // The flown-path check applies the same rule.
  const std::vector<Eigen::Vector3d> flown{{1, 1.5, 0.01}, {5, 1.5, 0.01}};
  EXPECT_TRUE(cm.check_path(flown, {}, 0.3).collision);
  EXPECT_FALSE(cm.check_path({{1, 1.5, 0.31}, {5, 1.5, 0.31}}, {}, 0.3).collision);
}

TEST(ClearanceMap, PolylinesAreSubdividedToTheStep) {
  const ClearanceMap cm(wall_map());
  // Two points either side of the wall: the segment between them crosses it.
  const std::vector<Eigen::Vector3d> points{{0.5, 1, 1}, {1.6, 1, 1}};
  const CollisionReport r = cm.check_path(points, {2.0, 3.0}, 0.001, 0.05);
  EXPECT_TRUE(r.collision);
  EXPECT_GT(r.t_first, 2.0 + (1.0 - 0.5 - 0.06) / 1.1);
  EXPECT_LT(r.t_first, 2.0 + (1.1 - 0.5) / 1.1);
  EXPECT_FALSE(cm.check_path({{0.5, 1, 1}, {0.5, 1.8, 1}}, {}, 0.2).collision);
}

TEST(ClearanceMap, TheFlownPathOfATrackedLineKeepsThePlannedClearance) {
  const ClearanceMap cm(wall_map());
  // Along the wall at 0.25 m from its face. Clearance is 1-Lipschitz in position, so the flown
  // path's differs from the plan's by at most the tracking error (about 2 cm here).
  const Trajectory line =
      rest_to_rest_quintic(Eigen::Vector3d(1.35, 0.3, 1), Eigen::Vector3d::UnitY(), 1.4, 2);
  SimOptions options;
  options.sample_stride = 10;
  const SimResult flight = simulate(line, QuadrotorParams{}, options);
  ASSERT_FALSE(flight.diverged);
  const CollisionReport planned = cm.check(line, 0.2), flown = check_flown(cm, flight, 0.2);
  EXPECT_FALSE(flown.collision);
  EXPECT_NEAR(flown.min_clearance_m, planned.min_clearance_m, flight.max_tracking_error_m + 1e-3);
  EXPECT_GT(flight.max_tracking_error_m, 0.005);
  EXPECT_NEAR(planned.min_clearance_m, 0.25, 1e-9);
  // A radius above the clearance makes both collide from the start.
  EXPECT_EQ(check_flown(cm, flight, 0.3).t_first, 0);
}

}  // namespace
}  // namespace mpb

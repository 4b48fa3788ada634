#include "mpbench/sim/spatial_sampling.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/test_trajectories.hpp"

namespace mpb {
namespace {

// Path length between two times by 200 chords (a lower estimate, converging as 1/n^2).
double arc_length(const Trajectory& t, double a, double b) {
  double len = 0;
  Eigen::Vector3d prev = t.position(a);
  for (int k = 1; k <= 200; ++k) {
    const Eigen::Vector3d p = t.position(a + (b - a) * k / 200);
    len += (p - prev).norm();
    prev = p;
  }
  return len;
}

void expect_spacing(const Trajectory& t, double max_step, double max_oversampling) {
  const std::vector<double> times = spatial_sample_times(t, max_step);
  ASSERT_GE(times.size(), 2u);
  EXPECT_EQ(times.front(), 0);
  EXPECT_EQ(times.back(), t.duration());
  double total = 0, longest = 0;
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    ASSERT_LT(times[k], times[k + 1]);
    const double len = arc_length(t, times[k], times[k + 1]);
    longest = std::max(longest, len);
    total += len;
  }
  EXPECT_LE(longest, max_step * (1 + 1e-9));
  // Not wastefully small either: within a factor of the fewest samples possible.
  const double fewest = std::ceil(total / max_step);
  EXPECT_LE(static_cast<double>(times.size() - 1), max_oversampling * fewest + t.pieces())
      << "length " << total << " samples " << times.size();
}

TEST(SpatialSampling, StepsNeverExceedTheMaxStepAndAdaptToSpeed) {
  using namespace testing_traj;
  // Rest to rest (the speed goes through zero at both ends), fast, one piece.
  expect_spacing(rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 0.5), 12, 4),
                 0.05, 1.1);
  expect_spacing(rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 2.8, 0.2),
                 0.05, 1.1);
  // Many short Hermite pieces on a circle.
  expect_spacing(circle(Eigen::Vector3d::Zero(), 2.0, 1.5, 1.0, 0.1), 0.05, 1.1);
  // A coarse step on a single long slow piece.
  expect_spacing(rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 3, 20),
                 0.3, 1.6);  // coarse steps: the Taylor bound is looser
}

TEST(SpatialSampling, AStationaryTrajectoryNeedsOnlyItsEnds) {
  const std::vector<double> times =
      spatial_sample_times(testing_traj::constant_position(Eigen::Vector3d(1, 2, 3), 4.0), 0.05);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(times[1], 4.0);
  EXPECT_TRUE(spatial_sample_times(Trajectory{}, 0.05).empty());
  EXPECT_TRUE(
      spatial_sample_times(testing_traj::constant_position(Eigen::Vector3d::Zero(), 1), 0).empty());
}

}  // namespace
}  // namespace mpb

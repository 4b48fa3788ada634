#include "mpbench/sim/metrics.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/test_trajectories.hpp"

namespace mpb {
namespace {

using testing_traj::rest_to_rest_quintic;

// For p = L (10 s^3 - 15 s^4 + 6 s^5), s = t / T: jerk = (60 L / T^3)(1 - 6 s + 6 s^2) and
// int_0^1 (1 - 6 s + 6 s^2)^2 ds = 1 - 6 + 16 - 18 + 36/5 = 1/5, so int jerk^2 dt = 720 L^2/T^5.
TEST(JerkSquaredIntegral, MatchesTheClosedFormOfTheRestToRestQuintic) {
  const Trajectory t =
      rest_to_rest_quintic(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0.6, 0.8), 10, 5);
  EXPECT_NEAR(jerk_squared_integral(t), 720.0 * 100 / 3125, 1e-10);  // 23.04 m^2/s^5
  const Trajectory fast =
      rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 3, 1.5);
  EXPECT_NEAR(jerk_squared_integral(fast), 720.0 * 9 / std::pow(1.5, 5), 1e-9);
}

// The published script's variant: sqrt(720 L^2 / T^5) / T = sqrt(720) L / T^3.5.
TEST(JerkRootIntegralPerDuration, IsTheRootOfTheIntegralOverTheDuration) {
  const Trajectory t =
      rest_to_rest_quintic(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0.6, 0.8), 10, 5);
  EXPECT_NEAR(jerk_root_integral_per_duration(t), std::sqrt(720.0) * 10 / std::pow(5, 3.5), 1e-12);
  EXPECT_NEAR(jerk_root_integral_per_duration(t), 0.9600, 1e-4);  // vs 23.04 m^2/s^5
  EXPECT_EQ(jerk_root_integral_per_duration(Trajectory{}), 0);
}

TEST(JerkSquaredIntegral, DoesNotDependOnHowThePolynomialIsSplit) {
  // Quintic Hermite pieces through exact knots of a quintic reproduce it exactly.
  const Trajectory one =
      rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 10, 5);
  std::vector<double> ts{0, 0.7, 2.0, 3.1, 5.0};
  std::vector<Eigen::Vector3d> p, v, a;
  for (double t : ts) {
    p.push_back(one.position(t));
    v.push_back(one.velocity(t));
    a.push_back(one.acceleration(t));
  }
  const Trajectory split = Trajectory::from_knots(ts, p, v, a);
  EXPECT_NEAR(jerk_squared_integral(split), jerk_squared_integral(one), 1e-9);
  // A straight constant-velocity piece has no jerk at all.
  Trajectory::Coefficients c = Trajectory::Coefficients::Zero(3, 4);
  c.col(1) = Eigen::Vector3d(1, 2, 0);
  Trajectory cruise;
  cruise.add_piece(3.0, c);
  EXPECT_EQ(jerk_squared_integral(cruise), 0);
}

TEST(CheckLimits, ReportsTheQuinticsPeakSpeedAndFlatnessThrust) {
  const RobotLimits limits;
  const double L = 10, T = 5;
  const Trajectory line =
      rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), L, T);
  const LimitReport r = check_limits(line, limits);
  EXPECT_NEAR(r.max_speed, 1.875 * L / T, 1e-9);  // at s = 1/2
  // Peak acceleration 10 sqrt(3)/3 L / T^2 at s = 1/2 -+ sqrt(3)/6, sampled every 0.01 s.
  const double a_peak = 10 * std::sqrt(3.0) / 3 * L / (T * T);
  EXPECT_NEAR(r.max_acceleration, a_peak, 1e-3);
  EXPECT_NEAR(r.min_thrust, limits.mass * limits.gravity, 1e-9);  // at rest: m g
  EXPECT_NEAR(r.max_thrust, limits.mass * std::hypot(limits.gravity, a_peak), 1e-3);
  EXPECT_FALSE(r.within(limits));  // 3.75 m/s > 3 m/s
  const LimitReport slow = check_limits(
      rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), L, 7), limits);
  EXPECT_TRUE(slow.within(limits));

  // Upwards, thrust is m (g + a): a vertical dash needing 31 N + 5% breaks the thrust limit.
  const double a_up = 31.0 * 1.05 / limits.mass - limits.gravity;
  const double T_up = 2.0, L_up = a_up * T_up * T_up / (10 * std::sqrt(3.0) / 3);
  const LimitReport up = check_limits(
      rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), L_up, T_up), limits);
  EXPECT_NEAR(up.max_thrust, 31.0 * 1.05, 0.01);
  RobotLimits fast = limits;
  fast.v_max = 100;
  EXPECT_FALSE(up.within(fast));
  EXPECT_TRUE(up.within(fast, 0.06));
}

}  // namespace
}  // namespace mpb

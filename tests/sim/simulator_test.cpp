#include "mpbench/sim/simulator.hpp"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "sim/test_trajectories.hpp"

namespace mpb {
namespace {

using testing_traj::circle;
using testing_traj::constant_position;
using testing_traj::rest_to_rest_quintic;

TEST(Simulator, HoversAtEquilibriumThrustWithoutDrift) {
  const QuadrotorParams params;
  const Eigen::Vector3d p0(3, 4, 1.5);
  const SimResult r = simulate(constant_position(p0, 5.0), params);
  ASSERT_FALSE(r.diverged) << r.reason;
  EXPECT_LT(r.max_tracking_error_m, 1e-9);
  EXPECT_NEAR(r.flown_s, 5.0, 1e-12);
  const double omega_hover = std::sqrt(params.mass * params.gravity / 4 / params.k_thrust());
  for (const SimSample& s : r.samples)
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(s.rotor_speed[i], omega_hover, 1e-9 * omega_hover);
  EXPECT_LT((r.samples.back().p - p0).norm(), 1e-9);
  EXPECT_LT(r.samples.back().v.norm(), 1e-9);
  // Energy proxy: 4 omega^3 exactly; 2.04e10 (rad/s)^3 for the default vehicle.
  EXPECT_NEAR(r.mean_rotor_speed_cubed, 4 * std::pow(omega_hover, 3), 1e-9 * 2e10);
  EXPECT_NEAR(r.mean_rotor_speed_cubed, 2.044e10, 0.001e10);
  EXPECT_EQ(r.saturated_fraction, 0);
}

TEST(Simulator, TracksARestToRestLineWithinFiveMillimetres) {
  // 10 m in 5 s: peak speed 3.75 m/s, peak acceleration 2.31 m/s^2.
  SimOptions options;
  options.settle_s = 1.0;
  const Trajectory line =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(1, 0, 0), 10, 5);
  const SimResult r = simulate(line, QuadrotorParams{}, options);
  ASSERT_FALSE(r.diverged) << r.reason;
  // Measured 0.23 mm mean, 0.45 mm max (docs/simulator.md); the bounds leave a factor ~20.
  EXPECT_LT(r.mean_tracking_error_m, 0.005);
  EXPECT_GT(r.mean_tracking_error_m, 0);  // the attitude must lag: an exact zero is a bug
  EXPECT_LT(r.max_tracking_error_m, 0.01);
  EXPECT_LT((r.samples.back().p - Eigen::Vector3d(11, 1, 2)).norm(), 0.01);
  // Speeding up costs energy: more than hovering for the same time.
  const SimResult hover = simulate(constant_position(Eigen::Vector3d(1, 1, 2), 6.0), {});
  EXPECT_GT(r.mean_rotor_speed_cubed, hover.mean_rotor_speed_cubed);
}

TEST(Simulator, TracksACircleWithinFiveMillimetres) {
  // Radius 2 m at 2 m/s: 2 m/s^2 centripetal, two turns; starts on the circle at speed.
  const Trajectory c = circle(Eigen::Vector3d(5, 5, 2), 2.0, 1.0, 2.0);
  const SimResult r = simulate(c, QuadrotorParams{});
  ASSERT_FALSE(r.diverged) << r.reason;
  // Measured 0.18 mm mean, 0.19 mm max.
  EXPECT_LT(r.mean_tracking_error_m, 0.005);
  EXPECT_LT(r.max_tracking_error_m, 0.01);
  EXPECT_GT(r.mean_tracking_error_m, 0);
  EXPECT_EQ(r.saturated_fraction, 0);
  // Banked turn: the mean thrust exceeds hover (m sqrt(g^2 + a^2) > m g), so does the energy.
  const double omega_hover =
      std::sqrt(QuadrotorParams{}.hover_thrust() / QuadrotorParams{}.k_thrust());
  EXPECT_GT(r.mean_rotor_speed_cubed, 4 * std::pow(omega_hover, 3) * 1.01);
}

TEST(Simulator, MotorLagKeepsHoverExactAndAddsTrackingError) {
  SimOptions lag;
  lag.motor_time_constant_s = 0.03;
  const QuadrotorParams params;
  const SimResult hover = simulate(constant_position(Eigen::Vector3d(1, 1, 1), 2.0), params, lag);
  ASSERT_FALSE(hover.diverged) << hover.reason;
  EXPECT_LT(hover.max_tracking_error_m, 1e-9);
  const double omega_hover = std::sqrt(params.hover_thrust() / params.k_thrust());
  EXPECT_NEAR(hover.samples.back().rotor_speed[2], omega_hover, 1e-9 * omega_hover);

  const Trajectory line =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(1, 0, 0), 10, 5);
  const SimResult ideal = simulate(line, params);
  const SimResult lagged = simulate(line, params, lag);
  ASSERT_FALSE(lagged.diverged) << lagged.reason;
  EXPECT_GT(lagged.mean_tracking_error_m, 1.3 * ideal.mean_tracking_error_m);  // 0.39 vs 0.23 mm
  EXPECT_LT(lagged.mean_tracking_error_m, 0.05);
}

TEST(Simulator, SamplesEveryStrideAndTheFinalState) {
  SimOptions options;
  options.sample_stride = 10;
  const SimResult r = simulate(constant_position(Eigen::Vector3d(1, 1, 1), 5.0), {}, options);
  // 2500 steps: steps 0, 10, ..., 2490 and the final state at t = 5.
  ASSERT_EQ(r.samples.size(), 251u);
  EXPECT_NEAR(r.samples[1].t, 10 * 0.002, 1e-12);
  EXPECT_NEAR(r.samples.back().t, 5.0, 1e-12);
}

TEST(Simulator, IsDeterministic) {
  const Trajectory c = circle(Eigen::Vector3d(0, 0, 1), 1.5, 1.2, 0.5);
  const SimResult a = simulate(c, {}), b = simulate(c, {});
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(std::memcmp(a.samples[k].p.data(), b.samples[k].p.data(), sizeof(double) * 3), 0);
    ASSERT_EQ(a.samples[k].rotor_speed, b.samples[k].rotor_speed);
  }
  EXPECT_EQ(a.mean_rotor_speed_cubed, b.mean_rotor_speed_cubed);
}

TEST(Simulator, ReportsDivergenceOnAnUnflyableReference) {
  // 50 m in 1 s needs ~290 m/s^2: the rotors saturate and the error passes the 2 m bound.
  const Trajectory dash =
      rest_to_rest_quintic(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 50, 1);
  const SimResult r = simulate(dash, {});
  EXPECT_TRUE(r.diverged);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_LT(r.flown_s, 1.0);
  EXPECT_GT(r.saturated_fraction, 0);
}

TEST(Simulator, RejectsARateBelow500Hz) {
  SimOptions options;
  options.rate_hz = 100;
  EXPECT_TRUE(options.invalid().has_value());
  const SimResult r = simulate(constant_position(Eigen::Vector3d::Zero(), 1), {}, options);
  EXPECT_TRUE(r.diverged);
  EXPECT_NE(r.reason.find("rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace mpb

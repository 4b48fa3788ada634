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

double hover_speed(const QuadrotorParams& params, const SimOptions& options) {
  return std::sqrt(params.hover_thrust() / options.thrust_coefficient(params));
}

TEST(Simulator, HoversAtEquilibriumThrustWithoutDrift) {
  // The paper's set-up (defaults): 1000 Hz body, 100 Hz position loop, lagging rotors.
  const QuadrotorParams params;
  const SimOptions options;
  const Eigen::Vector3d p0(3, 4, 1.5);
  const SimResult r = simulate(constant_position(p0, 5.0), params, options);
  ASSERT_FALSE(r.diverged) << r.reason;
  EXPECT_LT(r.max_tracking_error_m, 1e-9);
  EXPECT_NEAR(r.flown_s, 5.0, 1e-12);
  // F250 rotors: k = 7.75 N / (17096 rpm)^2, hover at sqrt(3.679 N / k) = 11,779 rpm.
  const double omega_hover = hover_speed(params, options);
  EXPECT_NEAR(omega_hover / kRpm, 17096 * std::sqrt(1.5 * 9.81 / 31.0), 1e-6);
  for (const SimSample& s : r.samples)
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(s.rotor_speed[i], omega_hover, 1e-9 * omega_hover);
  EXPECT_LT((r.samples.back().p - p0).norm(), 1e-9);
  EXPECT_LT(r.samples.back().v.norm(), 1e-9);
  // Energy: int sum w^3 dt = 4 w^3 T exactly, 4 x 1233.5^3 x 5 s = 3.75e10 (rad/s)^3 s.
  const double per_second = 4 * std::pow(omega_hover, 3);
  EXPECT_NEAR(r.rotor_speed_cubed_integral, per_second * 5.0, 1e-9 * per_second * 5.0);
  EXPECT_NEAR(r.mean_rotor_speed_cubed, per_second, 1e-9 * per_second);
  EXPECT_NEAR(per_second, 0.7506e10, 0.0001e10);
  EXPECT_EQ(r.saturated_fraction, 0);
}

// With every effect off, the simulator flies exactly as this project's earlier ideal one did:
// the numbers are that simulator's (commit 2647415, `simulate` with its default SimOptions).
TEST(Simulator, WithEveryEffectOffReturnsTheIdealSimulatorsResults) {
  const SimOptions ideal = SimOptions::ideal();
  const QuadrotorParams params;
  struct Case {
    Trajectory reference;
    double settle_s, mean, max, cubed;
    Eigen::Vector3d end;
  };
  const Case cases[] = {
      {rest_to_rest_quintic(Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(1, 0, 0), 10, 5), 1.0,
       0.00023591782947546237, 0.00045371495246174546, 20803788607.080723,
       Eigen::Vector3d(11.000123964244475, 1, 1.9999964993006456)},
      {circle(Eigen::Vector3d(5, 5, 2), 2.0, 1.0, 2.0), 0, 0.00018030345791848637,
       0.00019158163817749584, 21073924447.685417,
       Eigen::Vector3d(6.9998425848283938, 5.0000986003075631, 1.9999599120716591)},
      {rest_to_rest_quintic(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.6, 0, 0.8), 6, 3), 0,
       0.0006501701963125728, 0.0010964508487870221, 21277620892.553158,
       Eigen::Vector3d(3.5990895737646649, 0, 5.7996174673499805)},
  };
  for (const Case& c : cases) {
    SimOptions o = ideal;
    o.settle_s = c.settle_s;
    const SimResult r = simulate(c.reference, params, o);
    ASSERT_FALSE(r.diverged) << r.reason;
    EXPECT_NEAR(r.mean_tracking_error_m, c.mean, 1e-9);
    EXPECT_NEAR(r.max_tracking_error_m, c.max, 1e-9);
    EXPECT_NEAR(r.mean_rotor_speed_cubed, c.cubed, 1e-9 * c.cubed);
    EXPECT_LT((r.samples.back().p - c.end).norm(), 1e-9);
    EXPECT_EQ(r.saturated_fraction, 0);
  }
}

TEST(Simulator, TracksARestToRestLineWithinTheCentimetreRange) {
  // 10 m in 5 s: peak speed 3.75 m/s, peak acceleration 2.31 m/s^2.
  const Trajectory line =
      rest_to_rest_quintic(Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(1, 0, 0), 10, 5);
  SimOptions options;
  options.settle_s = 1.0;
  options.odometry_delay_s = 0;  // the latency-free stack first
  const SimResult r = simulate(line, QuadrotorParams{}, options);
  ASSERT_FALSE(r.diverged) << r.reason;
  // Measured 1.54 cm mean, 2.6 cm max: the paper's 1.3 to 3.6 cm. Most of it is the tracker's
  // missing jerk: fed forward, the same flight is 9x closer (0.17 cm).
  EXPECT_GT(r.mean_tracking_error_m, 0.01);
  EXPECT_LT(r.mean_tracking_error_m, 0.025);
  EXPECT_LT(r.max_tracking_error_m, 0.04);
  SimOptions with_jerk = options;
  with_jerk.jerk_feedforward = true;
  EXPECT_LT(simulate(line, QuadrotorParams{}, with_jerk).mean_tracking_error_m,
            0.25 * r.mean_tracking_error_m);
  EXPECT_LT((r.samples.back().p - Eigen::Vector3d(11, 1, 2)).norm(), 0.01);
  // The ideal simulator tracks the same line 60x better (0.24 mm).
  SimOptions ideal = SimOptions::ideal();
  ideal.settle_s = 1.0;
  EXPECT_GT(r.mean_tracking_error_m,
            30 * simulate(line, QuadrotorParams{}, ideal).mean_tracking_error_m);
  // The default 5 ms odometry latency adds up to v d = 1.9 cm along the path at the peak speed.
  SimOptions latency = options;
  latency.odometry_delay_s = SimOptions{}.odometry_delay_s;
  const SimResult late = simulate(line, QuadrotorParams{}, latency);
  EXPECT_GT(late.mean_tracking_error_m, 1.2 * r.mean_tracking_error_m);
  EXPECT_LT(late.mean_tracking_error_m, r.mean_tracking_error_m + 3.75 * 0.005);
  // Speeding up costs energy: more than hovering for the same time.
  const SimResult hover = simulate(constant_position(Eigen::Vector3d(1, 1, 2), 6.0), {});
  EXPECT_GT(r.rotor_speed_cubed_integral, hover.rotor_speed_cubed_integral);
}

TEST(Simulator, TrackingErrorAndEnergyAreTheMeanAndIntegralOverEveryStep) {
  // The definitions, checked against the samples: with stride 1 and instant rotors, the mean of
  // ||p - p_ref|| over the samples is the reported mean, and sum_i w_i^3 dt over the steps is
  // the reported integral.
  SimOptions o;
  o.sample_stride = 1;
  o.motor_time_constant_s = 0;
  const Trajectory c = circle(Eigen::Vector3d(0, 0, 2), 1.5, 1.2, 0.5);
  const SimResult r = simulate(c, QuadrotorParams{}, o);
  ASSERT_FALSE(r.diverged) << r.reason;
  // Every state from t = 0 to the end is a sample; sample k's rotor speeds act for one step.
  const size_t n = r.samples.size();
  const auto steps = static_cast<size_t>(std::ceil(c.duration() * 1000 - 1e-9));
  ASSERT_EQ(n, steps + 1);
  double error = 0, energy = 0, peak = 0;
  const double dt = c.duration() / static_cast<double>(steps);
  for (size_t k = 0; k < n; ++k) {
    const double e = (r.samples[k].p - r.samples[k].p_ref).norm();
    error += e;
    peak = std::max(peak, e);
    if (k < steps) energy += r.samples[k].rotor_speed.array().cube().sum() * dt;
  }
  EXPECT_NEAR(r.mean_tracking_error_m, error / static_cast<double>(n), 1e-12);
  EXPECT_NEAR(r.max_tracking_error_m, peak, 1e-15);
  EXPECT_NEAR(r.rotor_speed_cubed_integral, energy, 1e-9 * energy);
}

TEST(Simulator, TracksACircleAndPaysForTheBank) {
  // Radius 2 m at 2 m/s: 2 m/s^2 centripetal, two turns; starts on the circle at speed, with
  // the heading 90 degrees off the path's (the tracker turns it at pi/2 rad/s). Measured 2.1 cm.
  const Trajectory c = circle(Eigen::Vector3d(5, 5, 2), 2.0, 1.0, 2.0);
  const SimResult r = simulate(c, QuadrotorParams{});
  ASSERT_FALSE(r.diverged) << r.reason;
  EXPECT_GT(r.mean_tracking_error_m, 0.01);
  EXPECT_LT(r.mean_tracking_error_m, 0.04);
  EXPECT_EQ(r.saturated_fraction, 0);
  // On the planner model's airframe (3x the F250's roll inertia, 6x its yaw inertia, 1.5x its
  // yaw torque per newton) the same turn saturates the rotors: yaw is its weakest axis.
  SimOptions heavy;
  heavy.airframe = Airframe::planner_model;
  EXPECT_GT(simulate(c, QuadrotorParams{}, heavy).saturated_fraction, 0.005);
  // Banked turn: the mean thrust exceeds hover (m sqrt(g^2 + a^2) > m g), so does the energy.
  const SimOptions defaults;
  const double w = hover_speed(QuadrotorParams{}, defaults);
  EXPECT_GT(r.mean_rotor_speed_cubed, 4 * std::pow(w, 3) * 1.01);
}

// A command above the rotors' range is clipped at max thrust, and the vehicle falls behind.
TEST(Simulator, ClipsASaturatedCommandAtMaxThrustAndTrackingErrorGrows) {
  // Straight up, peak acceleration (10 sqrt(3) / 3) L / T^2: 3 m in 2 s needs 4.3 m/s^2 up,
  // m (g + a) = 21.2 N, on a vehicle whose rotors give 20 N in all; slowing down needs
  // m (g - a) = 8.2 N, inside the range. The same rotors on a vehicle rated 60 N (higher top
  // speed, same thrust constant) never saturate.
  const Trajectory climb =
      rest_to_rest_quintic(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitZ(), 3, 2);
  QuadrotorParams rated, strong;
  rated.max_thrust = 20;
  strong.max_thrust = 60;
  SimOptions limited, free;
  free.max_rotor_speed_rpm = limited.max_rotor_speed_rpm * std::sqrt(60 / 20.0);
  ASSERT_NEAR(free.thrust_coefficient(strong), limited.thrust_coefficient(rated), 1e-15);
  free.sample_stride = limited.sample_stride = 1;
  const SimResult a = simulate(climb, strong, free), b = simulate(climb, rated, limited);
  ASSERT_FALSE(a.diverged) << a.reason;
  ASSERT_FALSE(b.diverged) << b.reason;
  EXPECT_EQ(a.saturated_fraction, 0);
  EXPECT_GT(b.saturated_fraction, 0.05);
  // Clipped at max thrust: no rotor ever turns faster than the top speed, and they reach it.
  const double w_max = limited.max_rotor_speed();
  double top = 0, top_free = 0;
  for (const SimSample& s : b.samples) top = std::max(top, s.rotor_speed.maxCoeff());
  for (const SimSample& s : a.samples) top_free = std::max(top_free, s.rotor_speed.maxCoeff());
  EXPECT_LE(top, w_max * (1 + 1e-12));
  EXPECT_GT(top, w_max * (1 - 1e-3));
  EXPECT_GT(top_free, w_max * 1.02);  // what the manoeuvre asked for
  EXPECT_NEAR(limited.thrust_coefficient(rated) * w_max * w_max, rated.max_thrust / 4, 1e-9);
  EXPECT_GT(b.max_tracking_error_m, 2 * a.max_tracking_error_m);
  EXPECT_GT(b.mean_tracking_error_m, 2 * a.mean_tracking_error_m);
}

// Zero-order hold of the position loop: the held command lags the reference by half a period
// on average. On a constant-jerk reference (a = j t) that is an acceleration deficit of
// j T_hold / 2, which the position loop balances with a steady error e = -j T_hold / (2 k_x).
// So holding for 10 ms instead of 1 ms moves the x error by j (0.010 - 0.001) / (2 k_x).
TEST(Simulator, HoldingTheCommandAt100HzLagsByHalfAPeriod) {
  const double j = 2.0, T = 4.0;
  Trajectory::Coefficients coefficients = Trajectory::Coefficients::Zero(3, 4);
  coefficients.col(0) = Eigen::Vector3d(0, 0, 2);
  coefficients.col(3) = Eigen::Vector3d(j / 6, 0, 0);
  Trajectory ramp;
  ramp.add_piece(T, coefficients);
  auto steady_error = [&](double control_rate_hz) {
    SimOptions o;
    o.control_rate_hz = control_rate_hz;
    o.motor_time_constant_s = 0;  // the hold alone
    o.sample_stride = 1;
    const SimResult r = simulate(ramp, QuadrotorParams{}, o);
    EXPECT_FALSE(r.diverged) << r.reason;
    double sum = 0;
    int n = 0;
    for (const SimSample& s : r.samples)
      if (s.t >= 3.0 && s.t < 3.5) sum += s.p.x() - s.p_ref.x(), ++n;  // settled, whole periods
    return sum / n;
  };
  const double kx = Se3Gains{}.k_position.x();
  const double expected = j * (0.010 - 0.001) / (2 * kx);  // 1.22 mm
  const double measured = steady_error(1000) - steady_error(100);
  EXPECT_NEAR(measured, expected, 0.1 * expected) << "expected " << expected;
}

TEST(Simulator, NoiseAndGustsAreDeterministicForASeed) {
  SimOptions o;
  o.position_noise_m = 0.01;
  o.velocity_noise_mps = 0.02;
  o.gust_force_n = 1.5;
  o.seed = 42;
  const Trajectory c = circle(Eigen::Vector3d(0, 0, 2), 1.5, 1.2, 0.5);
  const SimResult a = simulate(c, {}, o), b = simulate(c, {}, o);
  ASSERT_FALSE(a.diverged) << a.reason;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k)
    ASSERT_EQ(std::memcmp(a.samples[k].p.data(), b.samples[k].p.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(a.mean_tracking_error_m, b.mean_tracking_error_m);
  EXPECT_EQ(a.rotor_speed_cubed_integral, b.rotor_speed_cubed_integral);
  SimOptions other = o;
  other.seed = 43;
  EXPECT_NE(simulate(c, {}, other).mean_tracking_error_m, a.mean_tracking_error_m);
  // Both disturb: hovering under either is no longer exact.
  for (int which = 0; which < 2; ++which) {
    SimOptions one;
    one.seed = 7;
    (which == 0 ? one.position_noise_m : one.gust_force_n) = which == 0 ? 0.01 : 1.5;
    const SimResult r = simulate(constant_position(Eigen::Vector3d(0, 0, 2), 3.0), {}, one);
    ASSERT_FALSE(r.diverged) << r.reason;
    EXPECT_GT(r.mean_tracking_error_m, 1e-4) << which;
  }
}

TEST(Simulator, DragMakesTheVehicleTrailAConstantVelocityCruise) {
  // A 3 m/s cruise. Without drag it needs no force; with drag c the position loop (no integral
  // action, as in kr_mav_control's defaults) must push c v from a steady lag e = c v / (m k_x).
  const double v = 3, c = 0.3;
  Trajectory::Coefficients coefficients = Trajectory::Coefficients::Zero(3, 2);
  coefficients.col(0) = Eigen::Vector3d(0, 0, 2);
  coefficients.col(1) = Eigen::Vector3d(v, 0, 0);
  Trajectory cruise;
  cruise.add_piece(6.0, coefficients);
  SimOptions still;
  still.random_initial_yaw = false;  // no heading change: the cruise alone
  still.odometry_delay_s = 0;        // nor the latency's lead (tested below)
  still.yaw = YawMode::zero;
  SimOptions draggy = still;
  draggy.drag_coefficient = c;
  const SimResult a = simulate(cruise, {}, still), b = simulate(cruise, {}, draggy);
  ASSERT_FALSE(b.diverged) << b.reason;
  EXPECT_LT(a.max_tracking_error_m, 1e-6);
  const QuadrotorParams params;
  const double expected = c * v / (params.mass * Se3Gains{}.k_position.x());  // 8.1 cm
  const SimSample& end = b.samples.back();
  EXPECT_NEAR(end.p.x() - end.p_ref.x(), -expected, 0.05 * expected);
  // Tilted into the drag: body z leans forward.
  EXPECT_GT((end.q * Eigen::Vector3d::UnitZ()).x(), 0.01);
}

TEST(Simulator, OdometryDelayMakesTheVehicleLeadAConstantVelocityCruiseByVTimesTheDelay) {
  // The position loop compares the state of d ago, p(t) - v d, with the reference of now, so
  // it settles where that looks right: the vehicle leads the reference by v d.
  const double v = 3;
  Trajectory::Coefficients coefficients = Trajectory::Coefficients::Zero(3, 2);
  coefficients.col(0) = Eigen::Vector3d(0, 0, 2);
  coefficients.col(1) = Eigen::Vector3d(v, 0, 0);
  Trajectory cruise;
  cruise.add_piece(6.0, coefficients);
  SimOptions options;
  options.random_initial_yaw = false;
  options.yaw = YawMode::zero;
  for (const double delay : {0.005, 0.02}) {
    options.odometry_delay_s = delay;
    const SimResult r = simulate(cruise, {}, options);
    ASSERT_FALSE(r.diverged) << r.reason;
    const SimSample& end = r.samples.back();
    EXPECT_NEAR(end.p.x() - end.p_ref.x(), v * delay, 0.02 * v * delay) << delay;  // 1.5, 6 cm
    EXPECT_NEAR(end.p.y() - end.p_ref.y(), 0, 1e-6);
  }
  options.odometry_delay_s = 0;
  EXPECT_LT(simulate(cruise, {}, options).max_tracking_error_m, 1e-6);
}

TEST(Simulator, SamplesEveryStrideAndTheFinalState) {
  SimOptions options;
  options.sample_stride = 10;
  const SimResult r = simulate(constant_position(Eigen::Vector3d(1, 1, 1), 5.0), {}, options);
  // 5000 steps: steps 0, 10, ..., 4990 and the final state at t = 5.
  ASSERT_EQ(r.samples.size(), 501u);
  EXPECT_NEAR(r.samples[1].t, 10 * 0.001, 1e-12);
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
  EXPECT_EQ(a.rotor_speed_cubed_integral, b.rotor_speed_cubed_integral);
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

TEST(Simulator, RejectsInconsistentOptions) {
  auto reason = [](const SimOptions& o) {
    const SimResult r = simulate(constant_position(Eigen::Vector3d::Zero(), 1), {}, o);
    EXPECT_TRUE(r.diverged);
    return r.reason;
  };
  SimOptions slow;
  slow.physics_rate_hz = 100;
  EXPECT_NE(reason(slow).find("physics_rate_hz must be in [200"), std::string::npos);
  SimOptions odd;
  odd.control_rate_hz = 300;
  EXPECT_NE(reason(odd).find("control_rate_hz must divide physics_rate_hz"), std::string::npos);
  SimOptions fast;
  fast.control_rate_hz = 2000;
  EXPECT_NE(reason(fast).find("must not exceed"), std::string::npos);
  SimOptions inverted;
  inverted.min_rotor_speed_rpm = 20000;
  EXPECT_NE(reason(inverted).find("must be below max_rotor_speed_rpm"), std::string::npos);
}

}  // namespace
}  // namespace mpb

#include "mpbench/sim/disturbances.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mpb {
namespace {

TEST(NormalSource, HasZeroMeanUnitVarianceAndRepeatsForASeed) {
  NormalSource a(11), b(11), c(12);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    differs |= x != c.next();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0, 4 / std::sqrt(n));  // 4 standard errors
  EXPECT_NEAR(sum2 / n, 1, 4 * std::sqrt(2.0 / n));
}

// An Ornstein-Uhlenbeck process with sigma and tau: variance sigma^2 at every time (it starts
// stationary) and autocorrelation exp(-lag / tau).
TEST(GustForce, HasTheStatedSpreadAndCorrelationTime) {
  const double sigma = 2.0, tau = 0.5, dt = 0.01;
  GustForce gust(sigma, tau, dt, 5);
  const int n = 400000, lag = 50;  // lag = tau: correlation 1/e
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) {
    x[k] = gust.force().x();
    gust.advance();
  }
  double var = 0, cov = 0;
  for (int k = 0; k < n; ++k) var += x[k] * x[k];
  for (int k = 0; k + lag < n; ++k) cov += x[k] * x[k + lag];
  var /= n;
  cov /= n - lag;
  // n dt / tau = 8,000 correlation times: the estimates are good to a few percent.
  EXPECT_NEAR(std::sqrt(var), sigma, 0.05 * sigma);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.05);
}

TEST(GustForce, IsSilentWhenOff) {
  GustForce off(0, 1, 0.001, 3);
  off.advance();
  EXPECT_EQ(off.force(), Eigen::Vector3d::Zero());
}

TEST(OdometryNoise, PerturbsOnlyPositionAndVelocity) {
  OdometryNoise noise(0.01, 0.02, 9);
  QuadrotorState truth;
  truth.p = Eigen::Vector3d(1, 2, 3);
  truth.w = Eigen::Vector3d(0.1, 0, 0);
  const QuadrotorState seen = noise.measure(truth);
  EXPECT_GT((seen.p - truth.p).norm(), 0);
  EXPECT_LT((seen.p - truth.p).norm(), 0.1);
  EXPECT_GT(seen.v.norm(), 0);
  EXPECT_EQ(seen.w, truth.w);
  EXPECT_EQ(seen.q.coeffs(), truth.q.coeffs());
  OdometryNoise none(0, 0, 9);
  EXPECT_EQ(none.measure(truth).p, truth.p);
}

TEST(ExternalLoads, DragOpposesTheBodyHorizontalVelocityAndForcesPush) {
  const QuadrotorParams params;
  QuadrotorState x;
  x.v = Eigen::Vector3d(2, 0, 1);
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(params.hover_thrust());
  ExternalLoads loads;
  loads.drag_coefficient = 0.3;
  loads.force = Eigen::Vector3d(0, 0.6, 0);
  const Eigen::Vector3d a = quadrotor_dynamics(params, x, hover, loads).v_dot;
  // Level body: drag -c v_x / m on x, none along the thrust axis; the force adds f / m on y.
  EXPECT_NEAR(a.x(), -0.3 * 2 / params.mass, 1e-12);
  EXPECT_NEAR(a.y(), 0.6 / params.mass, 1e-12);
  EXPECT_NEAR(a.z(), 0, 1e-12);
  // No loads: the same as the plain dynamics, and RK4 with equal stage thrusts is the old step.
  const StepThrusts same{hover, hover, hover};
  const QuadrotorState y1 = rk4_step(params, x, hover, 0.01);
  const QuadrotorState y2 = rk4_step(params, x, same, ExternalLoads{}, 0.01);
  EXPECT_LT((y1.p - y2.p).norm() + (y1.v - y2.v).norm(), 1e-15);
}

}  // namespace
}  // namespace mpb

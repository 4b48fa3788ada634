#include "mpbench/sim/rotors.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mpb {
namespace {

TEST(RotorLag, StepResponseReachesSixtyThreePercentAfterOneTimeConstant) {
  const double tau = 0.05, dt = 0.001;
  RotorLag rotors(tau, dt);
  rotors.reset(Eigen::Vector4d::Constant(1000));
  const Eigen::Vector4d command(2000, 1000, 500, 0);
  for (int k = 0; k < 50; ++k) rotors.advance(command);  // t = tau
  const Eigen::Vector4d expected =
      command + (Eigen::Vector4d::Constant(1000) - command) * std::exp(-1.0);
  EXPECT_LT((rotors.speeds() - expected).norm(), 1e-9);
  EXPECT_NEAR(rotors.speeds()[0], 1000 + 1000 * (1 - std::exp(-1.0)), 1e-9);  // 1632 rad/s
}

// A first-order lag turns a ramp u = r t into r (t - tau) once the transient has died out: the
// rotors deliver their commanded speed (and so thrust) one time constant late. The command is
// held over each step, which adds half a step (and dt^2 / (12 tau) = 1.7e-6 s at second order).
TEST(RotorLag, DelaysARampByItsTimeConstant) {
  const double tau = 0.05, dt = 0.001, rate = 4000;  // rad/s per second
  RotorLag rotors(tau, dt);
  rotors.reset(Eigen::Vector4d::Zero());
  for (int k = 0; k < 1000; ++k)  // 20 time constants
    rotors.advance(Eigen::Vector4d::Constant(rate * k * dt));
  const double t = 1000 * dt, commanded_at = rotors.speeds()[0] / rate;
  EXPECT_NEAR(t - commanded_at, tau + dt / 2, 5e-6);
}

TEST(RotorLag, IntegratesTheCubeOfTheSpeedExactly) {
  const double tau = 0.03, dt = 0.002;
  RotorLag rotors(tau, dt);
  const Eigen::Vector4d start(1200, 800, 1500, 0), command(900, 1300, 1500, 600);
  rotors.reset(start);
  const RotorStep step = rotors.advance(command);
  // Simpson on 2,000 intervals of w(s) = c + (w0 - c) exp(-s / tau).
  for (int i = 0; i < 4; ++i) {
    auto w3 = [&](double s) {
      return std::pow(command[i] + (start[i] - command[i]) * std::exp(-s / tau), 3);
    };
    const int n = 2000;
    double sum = w3(0) + w3(dt);
    for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * w3(k * dt / n);
    EXPECT_NEAR(step.speed_cubed_integral[i], sum * dt / n / 3, 1e-9 * sum * dt / n);
  }
  EXPECT_EQ(step.start, start);
  EXPECT_NEAR(step.middle[0], 900 + 300 * std::exp(-dt / 2 / tau), 1e-9);
  EXPECT_EQ(step.end, rotors.speeds());
}

TEST(RotorLag, WithoutALagTakesTheCommandAtOnce) {
  RotorLag rotors(0, 0.001);
  rotors.reset(Eigen::Vector4d::Constant(100));
  const Eigen::Vector4d command(1, 2, 3, 4);
  const RotorStep step = rotors.advance(command);
  EXPECT_EQ(step.start, command);
  EXPECT_EQ(step.end, command);
  EXPECT_NEAR(step.speed_cubed_integral.sum(), (1 + 8 + 27 + 64) * 0.001, 1e-15);
}

}  // namespace
}  // namespace mpb

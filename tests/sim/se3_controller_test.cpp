#include "mpbench/sim/se3_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mpb {
namespace {

TEST(Se3Controller, AtEquilibriumCommandsHoverThrustAndNoTorque) {
  const QuadrotorParams params;
  const Se3Controller controller(params);
  QuadrotorState x;
  x.p = Eigen::Vector3d(1, 2, 3);
  Se3Reference ref;
  ref.p = x.p;
  const Se3Command cmd = controller.compute(x, ref);
  EXPECT_NEAR(cmd.thrust, params.mass * params.gravity, 1e-12);
  EXPECT_LT(cmd.torque.norm(), 1e-12);
  EXPECT_TRUE(cmd.desired.R.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  const Eigen::Vector4d f = rotor_thrusts(params, cmd.wrench());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i], params.hover_thrust(), 1e-12);
}

TEST(Se3Controller, TorquesOpposeATiltAndForcesOpposeAnOffset) {
  const Se3Controller controller{QuadrotorParams{}};
  Se3Reference ref;
  QuadrotorState rolled;
  rolled.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  EXPECT_LT(controller.compute(rolled, ref).torque.x(), 0);
  QuadrotorState yawed;
  yawed.q = Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitZ()));
  EXPECT_GT(controller.compute(yawed, ref).torque.z(), 0);
  // Displaced along +x: the desired thrust direction tilts towards -x (rotation about +y < 0).
  QuadrotorState displaced;
  displaced.p = Eigen::Vector3d(0.5, 0, 0);
  const Se3Command cmd = controller.compute(displaced, ref);
  EXPECT_LT(cmd.desired.R(0, 2), 0);
  EXPECT_LT(cmd.torque.y(), 0);
}

// A smooth force history and yaw; the desired attitude's body rate must be R^T dR/dt.
TEST(DesiredAttitude, BodyRateMatchesCentralDifferencesOfTheAttitude) {
  auto force = [](double t) {
    return Eigen::Vector3d(3 * std::sin(1.3 * t), -2 * std::cos(0.7 * t), 14 + std::sin(2 * t));
  };
  auto force_dot = [](double t) {
    return Eigen::Vector3d(3.9 * std::cos(1.3 * t), 1.4 * std::sin(0.7 * t), 2 * std::cos(2 * t));
  };
  auto yaw = [](double t) { return 0.4 * t + 0.3 * std::sin(t); };
  auto yaw_rate = [](double t) { return 0.4 + 0.3 * std::cos(t); };
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 1.2, 2.9}) {
    const DesiredAttitude d = desired_attitude(force(t), force_dot(t), yaw(t), yaw_rate(t));
    EXPECT_TRUE((d.R.transpose() * d.R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(d.R.determinant(), 1, 1e-12);
    EXPECT_TRUE(d.R.col(2).isApprox(force(t).normalized(), 1e-12));
    // b1 is the heading projected onto the plane normal to b3: b2 is normal to the heading.
    const Eigen::Vector3d heading(std::cos(yaw(t)), std::sin(yaw(t)), 0);
    EXPECT_NEAR(d.R.col(1).dot(heading), 0, 1e-12);
    EXPECT_GT(d.R.col(0).dot(heading), 0.9);
    const Eigen::Matrix3d Rp = desired_attitude(force(t + h), force_dot(t + h), yaw(t + h), 0).R;
    const Eigen::Matrix3d Rm = desired_attitude(force(t - h), force_dot(t - h), yaw(t - h), 0).R;
    const Eigen::Matrix3d S = d.R.transpose() * (Rp - Rm) / (2 * h);
    const Eigen::Vector3d numeric(S(2, 1), S(0, 2), S(1, 0));
    EXPECT_LT((numeric - d.omega).norm(), 1e-7)
        << "t = " << t << " analytic " << d.omega.transpose() << " numeric " << numeric.transpose();
  }
}

TEST(DesiredAttitude, WrongForceRateGivesAWrongBodyRate) {
  // The check above can fail: feeding a force rate that is not the derivative is caught.
  const Eigen::Vector3d F(1, 0.5, 14), F_dot(0.8, -0.3, 0.1);
  const DesiredAttitude right = desired_attitude(F, F_dot, 0.2, 0.1);
  const DesiredAttitude wrong = desired_attitude(F, 2 * F_dot, 0.2, 0.1);
  EXPECT_GT((right.omega - wrong.omega).norm(), 1e-3);
}

}  // namespace
}  // namespace mpb

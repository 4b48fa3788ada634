#include <gtest/gtest.h>

#include <cmath>

#include "mpbench/dynamics/attitude.hpp"
#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {
namespace {

TEST(Quadrotor, HoverIsAnEquilibrium) {
  const QuadrotorParams P;
  QuadrotorState x;
  x.p = {1, 2, 3};
  x.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));  // any yaw
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(P.hover_thrust());
  const QuadrotorStateDot d = quadrotor_dynamics(P, x, hover);
  EXPECT_LT(d.p_dot.norm(), 1e-12);
  EXPECT_LT(d.v_dot.norm(), 1e-12);
  EXPECT_LT(d.w_dot.norm(), 1e-12);
  EXPECT_LT(d.q_dot.norm(), 1e-12);
  QuadrotorState y = x;
  for (int k = 0; k < 100; ++k) y = rk4_step(P, y, hover, 0.1);
  EXPECT_LT((y.p - x.p).norm(), 1e-9);
  EXPECT_LT(y.v.norm(), 1e-9);
  EXPECT_LT(y.q.angularDistance(x.q), 1e-9);
  // Slightly more thrust must climb: the equilibrium is not an artefact of zero dynamics.
  const QuadrotorStateDot up = quadrotor_dynamics(P, x, hover * 1.01);
  EXPECT_GT(up.v_dot.z(), 0.05);
}

TEST(Quadrotor, Rk4KeepsQuaternionUnitWhileTumbling) {
  const QuadrotorParams P;
  QuadrotorState x;
  x.w = {3, -2, 5};  // fast rates: the unnormalised integrator would drift visibly
  const Eigen::Vector4d f(2, 5, 3, 4);
  for (int k = 0; k < 200; ++k) {
    x = rk4_step(P, x, f, 0.1);
    ASSERT_NEAR(x.q.norm(), 1.0, 1e-12) << "step " << k;
  }
}

TEST(Quadrotor, MixerRoundTrips) {
  const QuadrotorParams P;
  const Eigen::Vector4d f(1.0, 2.5, 3.0, 0.5);
  const Eigen::Vector4d wrench = rotor_wrench(P, f);
  EXPECT_LT((rotor_thrusts(P, wrench) - f).norm(), 1e-12);
  // Rotor 1 on +y pushes up: a positive roll torque about +x.
  EXPECT_GT(rotor_wrench(P, Eigen::Vector4d(0, 1, 0, 0))[1], 0);
}

TEST(Attitude, CayleyAndRodriguesAreInverse) {
  const Eigen::Vector3d phi(0.3, -0.2, 0.9);
  EXPECT_LT((rodrigues(cayley_map(phi)) - phi).norm(), 1e-12);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, -1).normalized()));
  const Eigen::Quaterniond r = attitude_retract(q, phi);
  EXPECT_NEAR(r.norm(), 1.0, 1e-12);
  EXPECT_LT((attitude_error(r, q) - phi).norm(), 1e-12);
  // Sign of the quaternion does not change the error (q and -q are one rotation).
  const Eigen::Quaterniond neg(-r.w(), -r.x(), -r.y(), -r.z());
  EXPECT_LT((attitude_error(neg, q) - phi).norm(), 1e-12);
}

TEST(Attitude, AttitudeJacobianIsDerivativeOfRetraction) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.8, Eigen::Vector3d(0, 1, 1).normalized()));
  const AttitudeJacobian G = attitude_jacobian(quat_to_vector(q));
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
    const Eigen::Vector4d fd =
        (quat_to_vector(attitude_retract(q, e)) - quat_to_vector(attitude_retract(q, -e))) /
        (2 * h);
    EXPECT_LT((fd - G.col(i)).norm(), 1e-8) << i;
  }
  // quat_left / quat_right reproduce Eigen's product.
  const Eigen::Quaterniond p(0.1, 0.7, -0.3, 0.2);
  EXPECT_LT((quat_left(quat_to_vector(q)) * quat_to_vector(p) - quat_to_vector(q * p)).norm(),
            1e-12);
  EXPECT_LT((quat_right(quat_to_vector(q)) * quat_to_vector(p) - quat_to_vector(p * q)).norm(),
            1e-12);
}

}  // namespace
}  // namespace mpb

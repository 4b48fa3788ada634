// ALTRO's discrete quadrotor dynamics (backend/altro_dynamics): Jacobians against finite
// differences, the shared RK4 step, substep convergence, jerk and the error-state chart.
#include <gtest/gtest.h>

#include <cmath>

#include "mpbench/backend/altro_dynamics.hpp"

namespace mpb {
namespace {

AltroState tilted_moving_state() {
  AltroState x;
  x.body.p = {1, -2, 1.5};
  x.body.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -0.5, 0.3).normalized()));
  x.body.v = {1.2, -0.4, 0.3};
  x.body.w = {0.6, -1.1, 0.4};
  x.thrust = {3.1, 4.2, 3.9, 3.3};
  return x;
}

// Central differences of x_next(dx, du) (-) x_next(0, 0) in the error-state coordinates.
void finite_difference_jacobians(const AltroDynamics& dyn, const AltroState& x,
                                 const Eigen::Vector4d& u, AltroStateMatrix& A,
                                 AltroInputMatrix& B) {
  const AltroState y = dyn.step(x, u);
  const double h = 1e-6;
  for (int i = 0; i < kAltroErrorDim; ++i) {
    const AltroError e = AltroError::Unit(i) * h;
    A.col(i) = (state_error(dyn.step(state_retract(x, e), u), y) -
                state_error(dyn.step(state_retract(x, -e), u), y)) /
               (2 * h);
  }
  for (int i = 0; i < kAltroInputDim; ++i) {
    const Eigen::Vector4d e = Eigen::Vector4d::Unit(i) * h;
    B.col(i) = (state_error(dyn.step(x, u + e), y) - state_error(dyn.step(x, u - e), y)) / (2 * h);
  }
}

TEST(AltroDynamics, JacobiansMatchFiniteDifferences) {
  for (int substeps : {1, 3}) {
    SCOPED_TRACE(substeps);
    const AltroDynamics dyn(QuadrotorParams{}, 0.1, substeps);
    const AltroState x = tilted_moving_state();
    const Eigen::Vector4d u(12.0, -30.0, 5.0, 21.0);  // N/s: the thrusts ramp within the step
    AltroStateMatrix A, A_fd;
    AltroInputMatrix B, B_fd;
    dyn.jacobians(x, u, A, B);
    finite_difference_jacobians(dyn, x, u, A_fd, B_fd);
    EXPECT_LT((A - A_fd).cwiseAbs().maxCoeff(), 1e-6) << "A\n" << A << "\nfd\n" << A_fd;
    EXPECT_LT((B - B_fd).cwiseAbs().maxCoeff(), 1e-6) << "B\n" << B << "\nfd\n" << B_fd;
    // The check has teeth: a one-stage (Euler) Jacobian is far from the RK4 one at dt = 0.1,
    // and the thrust-rate input reaches the body within the step (B's body rows are not zero).
    EXPECT_GT((A - AltroStateMatrix::Identity()).cwiseAbs().maxCoeff(), 0.05);
    EXPECT_GT(B.topRows<kAltroBodyErrorDim>().cwiseAbs().maxCoeff(), 1e-3);
  }
}

// With zero thrust rate an interval is the simulator's RK4 step (rk4_step, the shared
// rigid-body model) once per substep, and the thrusts carry over; a rate ramps them exactly.
TEST(AltroDynamics, ZeroRateIsTheSharedRk4StepAndThrustsRampExactly) {
  const QuadrotorParams P;
  const AltroState x = tilted_moving_state();
  for (int substeps : {1, 4}) {
    const AltroDynamics dyn(P, 0.1, substeps);
    const AltroState y = dyn.step(x, Eigen::Vector4d::Zero());
    QuadrotorState z = x.body;
    for (int i = 0; i < substeps; ++i) z = rk4_step(P, z, x.thrust, 0.1 / substeps);
    EXPECT_LT((y.body.p - z.p).norm(), 1e-12) << substeps;
    EXPECT_LT((y.body.v - z.v).norm(), 1e-12) << substeps;
    EXPECT_LT((y.body.w - z.w).norm(), 1e-12) << substeps;
    EXPECT_LT(y.body.q.angularDistance(z.q), 1e-12) << substeps;
    EXPECT_EQ(y.thrust, x.thrust);
    const Eigen::Vector4d rate(10, -10, 5, 0);
    EXPECT_LT((dyn.step(x, rate).thrust - (x.thrust + 0.1 * rate)).norm(), 1e-12);
  }
}

// Substeps converge on the continuous flight: a thrust ramp from level hover, integrated in one
// interval with 1, 4 and 64 substeps; position error falls by about 4^5 from 1 to 4.
TEST(AltroDynamics, SubstepsConvergeOnTheContinuousFlight) {
  const QuadrotorParams P;
  AltroState x;
  x.body.p = {1, 1, 1.5};
  x.thrust.setConstant(P.hover_thrust());
  const Eigen::Vector4d rate(5, -3, 2, 1);
  auto fly = [&](int substeps) { return AltroDynamics(P, 0.1, substeps).step(x, rate); };
  const AltroState exact = fly(64), one = fly(1), four = fly(4);
  const double e1 = (one.body.p - exact.body.p).norm(), e4 = (four.body.p - exact.body.p).norm();
  EXPECT_GT(e1, 1e-5);
  EXPECT_LT(e4, 2e-7);
  EXPECT_LT(e4, e1 / 100);
}

// The jerk of the dynamics is the derivative of its acceleration along the flight: central
// differences of acceleration() over tiny steps.
TEST(AltroDynamics, JerkIsTheTimeDerivativeOfTheAcceleration) {
  const QuadrotorParams P;
  const AltroState x = tilted_moving_state();
  const Eigen::Vector4d rate(12.0, -30.0, 5.0, 21.0);
  const double h = 1e-5;
  const AltroDynamics fwd(P, h);
  // Backward step: the same ODE integrated with -h from x, thrust rate reversed in time.
  const AltroDynamics bwd(P, -h);
  const Eigen::Vector3d fd =
      (fwd.acceleration(fwd.step(x, rate)) - bwd.acceleration(bwd.step(x, rate))) / (2 * h);
  EXPECT_LT((fwd.jerk(x, rate) - fd).norm(), 1e-5) << fd.transpose();
  EXPECT_GT(fd.norm(), 1.0);
}

TEST(AltroDynamics, ErrorStateRoundTrips) {
  const AltroState x = tilted_moving_state();
  AltroError dx;
  dx << 0.1, -0.2, 0.3, 0.05, -0.1, 0.2, 1, 2, 3, -0.4, 0.5, -0.6, 0.7, -0.8, 0.9, -1.0;
  EXPECT_LT((state_error(state_retract(x, dx), x) - dx).norm(), 1e-12);
}

}  // namespace
}  // namespace mpb

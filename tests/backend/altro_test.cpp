#include <gtest/gtest.h>

#include <cmath>

#include "mpbench/backend/altro_dynamics.hpp"

namespace mpb {
namespace {

QuadrotorState tilted_moving_state() {
  QuadrotorState x;
  x.p = {1, -2, 1.5};
  x.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -0.5, 0.3).normalized()));
  x.v = {1.2, -0.4, 0.3};
  x.w = {0.6, -1.1, 0.4};
  return x;
}

// Central differences of x_next(dx, du) (-) x_next(0, 0) in the error-state coordinates.
void finite_difference_jacobians(const AltroDynamics& dyn, const QuadrotorState& x,
                                 const Eigen::Vector4d& u, AltroStateMatrix& A,
                                 AltroInputMatrix& B) {
  const QuadrotorState y = dyn.step(x, u);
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
  const AltroDynamics dyn(QuadrotorParams{}, 0.1);
  const QuadrotorState x = tilted_moving_state();
  const Eigen::Vector4d u(3.1, 4.2, 3.9, 3.3);
  AltroStateMatrix A, A_fd;
  AltroInputMatrix B, B_fd;
  dyn.jacobians(x, u, A, B);
  finite_difference_jacobians(dyn, x, u, A_fd, B_fd);
  EXPECT_LT((A - A_fd).cwiseAbs().maxCoeff(), 1e-6) << "A\n" << A << "\nfd\n" << A_fd;
  EXPECT_LT((B - B_fd).cwiseAbs().maxCoeff(), 1e-6) << "B\n" << B << "\nfd\n" << B_fd;
  // The check has teeth: a one-stage (Euler) Jacobian is far from the RK4 one at dt = 0.1.
  EXPECT_GT((A - AltroStateMatrix::Identity()).cwiseAbs().maxCoeff(), 0.05);
}

TEST(AltroDynamics, ErrorStateRoundTrips) {
  const QuadrotorState x = tilted_moving_state();
  AltroError dx;
  dx << 0.1, -0.2, 0.3, 0.05, -0.1, 0.2, 1, 2, 3, -0.4, 0.5, -0.6;
  EXPECT_LT((state_error(state_retract(x, dx), x) - dx).norm(), 1e-12);
}

}  // namespace
}  // namespace mpb

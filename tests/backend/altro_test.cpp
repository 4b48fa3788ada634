#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mpbench/backend/altro.hpp"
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

// Axis-aligned box as a polytope: six faces.
Polytope box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Polytope P;
  P.A.resize(6, 3);
  P.b.resize(6);
  for (int i = 0; i < 3; ++i) {
    P.A.row(2 * i) = Eigen::RowVector3d::Unit(i);
    P.b[2 * i] = hi[i];
    P.A.row(2 * i + 1) = -Eigen::RowVector3d::Unit(i);
    P.b[2 * i + 1] = -lo[i];
  }
  return P;
}

struct Problem1 {
  Corridor corridor;
  FrontEndResult frontend;
  BackEndRequest request() const {
    BackEndRequest r;
    r.corridor = &corridor;
    r.frontend = &frontend;
    return r;
  }
};

// A 10 m straight line along x at 1.5 m height inside a 1 m wide, 1 m high box.
Problem1 straight_problem() {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  p.frontend.path = {{1, 1, 1.5}, {11, 1, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 1.0}, {11.5, 1.5, 2.0})};
  return p;
}

// An L: 8 m along x, then 6 m along y, in two 1.2 m wide boxes that overlap at the corner.
Problem1 bend_problem() {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  p.frontend.path = {{1, 1, 1.5}, {9, 1, 1.5}, {9, 7, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.4, 0.4, 0.9}, {9.6, 1.6, 2.1}),
                          box({8.4, 0.4, 0.9}, {9.6, 7.6, 2.1})};
  return p;
}

void expect_feasible_knots(const AltroBackEnd& altro, const Problem1& p, const BackEndResult& r) {
  const QuadrotorParams P;
  // Re-simulate the knots: the trajectory's knot positions are the solver's states.
  const double dt = altro.options().horizon.dt;
  const int knots = static_cast<int>(std::lround(r.trajectory.duration() / dt)) + 1;
  ASSERT_GT(knots, 10);
  for (int k = 0; k < knots; ++k) {
    const Eigen::Vector3d x = r.trajectory.position(k * dt);
    bool inside = false;
    for (const Polytope& poly : p.corridor.polytopes) inside = inside || poly.contains(x, 1e-3);
    EXPECT_TRUE(inside) << "knot " << k << " at " << x.transpose();
    EXPECT_LE(r.trajectory.velocity(k * dt).norm(), RobotLimits{}.v_max + 1e-3) << k;
  }
}

TEST(Altro, StraightCorridorConvergesFeasibleAndArrives) {
  const Problem1 p = straight_problem();
  AltroBackEnd altro{AltroOptions{}};
  const BackEndResult r = altro.optimize(p.request());
  ASSERT_EQ(r.status, BackEndStatus::solved) << r.reason;
  EXPECT_LT(r.max_violation, 1e-3);
  EXPECT_GT(r.iterations, 0);
  const double T = r.trajectory.duration();
  EXPECT_LT((r.trajectory.position(T) - p.frontend.path.back()).norm(), 0.1);
  EXPECT_LT(r.trajectory.velocity(T).norm(), 0.2);
  expect_feasible_knots(altro, p, r);
  std::printf("straight: %d iterations, %.2f ms, cost %.3f, violation %.2e, T %.1f s\n",
              r.iterations, r.time_ms, r.cost, r.max_violation, T);
}

TEST(Altro, BendStaysInsideThePolytopesAtTheKnots) {
  const Problem1 p = bend_problem();
  AltroBackEnd altro{AltroOptions{}};
  const BackEndResult r = altro.optimize(p.request());
  ASSERT_EQ(r.status, BackEndStatus::solved) << r.reason;
  expect_feasible_knots(altro, p, r);
  const double T = r.trajectory.duration();
  EXPECT_LT((r.trajectory.position(T) - p.frontend.path.back()).norm(), 0.1);
  std::printf("bend: %d iterations, %.2f ms, cost %.3f, violation %.2e, T %.1f s\n", r.iterations,
              r.time_ms, r.cost, r.max_violation, T);
}

}  // namespace
}  // namespace mpb

#pragma once
// The hand-made ALTRO problems (a straight and a bent corridor of boxes) and the feasibility check
// of a solution, shared by the ALTRO solver tests (altro_test.cpp) and its reference and retiming
// tests (altro_reference_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "mpbench/backend/altro.hpp"
#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/corridor/corridor.hpp"

namespace mpb::altro_test {

inline TimedState timed(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  TimedState s;
  s.t = t;
  s.p = p;
  s.v = v;
  return s;
}

// Axis-aligned box as a polytope: six faces.
inline Polytope box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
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
inline Problem1 straight_problem() {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  p.frontend.path = {{1, 1, 1.5}, {11, 1, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 1.0}, {11.5, 1.5, 2.0})};
  return p;
}

// An L: 8 m along x, then 6 m along y, in two 1.2 m wide boxes that overlap at the corner.
inline Problem1 bend_problem() {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  p.frontend.path = {{1, 1, 1.5}, {9, 1, 1.5}, {9, 7, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.4, 0.4, 0.9}, {9.6, 1.6, 2.1}),
                          box({8.4, 0.4, 0.9}, {9.6, 7.6, 2.1})};
  return p;
}

// Every knot inside its corridor (some polytope), below v_max, thrusts within the rotor bounds,
// unit quaternions; and the Trajectory passes through the knots.
inline void expect_feasible_solution(const Problem1& p, const AltroSolution& s) {
  const QuadrotorParams P;
  const double tol = 1e-3;
  ASSERT_GT(s.states.size(), 10u);
  ASSERT_EQ(s.thrust_rates.size() + 1, s.states.size());
  for (size_t k = 0; k < s.states.size(); ++k) {
    const QuadrotorState& x = s.states[k].body;
    bool inside = false;
    for (const Polytope& poly : p.corridor.polytopes) inside = inside || poly.contains(x.p, tol);
    EXPECT_TRUE(inside) << "knot " << k << " at " << x.p.transpose();
    EXPECT_LE(x.v.norm(), RobotLimits{}.v_max + tol) << "knot " << k;
    EXPECT_NEAR(x.q.norm(), 1.0, 1e-12) << "knot " << k;
    EXPECT_LT((s.result.trajectory.position(k * s.dt) - x.p).norm(), 1e-9) << "knot " << k;
    EXPECT_GE(s.states[k].thrust.minCoeff(), -tol) << "knot " << k;
    EXPECT_LE(s.states[k].thrust.maxCoeff(), P.rotor_max_thrust() + tol) << "knot " << k;
  }
}

}  // namespace mpb::altro_test

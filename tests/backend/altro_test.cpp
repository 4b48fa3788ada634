#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "backend/backend_fixtures.hpp"
#include "mpbench/backend/altro.hpp"
#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/backend/altro_initial_guess.hpp"
#include "mpbench/backend/altro_reference.hpp"
#include "mpbench/backend/altro_retiming.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/corridor/corridor.hpp"

namespace mpb {
namespace {

TimedState timed(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  TimedState s;
  s.t = t;
  s.p = p;
  s.v = v;
  return s;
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

TEST(AltroReference, GeometricPathGetsTrapezoidTimingAndItsPolytopes) {
  const Problem1 p = bend_problem();  // 14 m: T = 14 / 1.8 + 0.9 = 8.68 s -> 87 intervals
  AltroHorizonOptions no_turn_limit;
  no_turn_limit.turn_window = 0;
  no_turn_limit.cruise_fraction = 0.6;
  const auto ref = build_altro_reference(p.frontend, p.corridor, RobotLimits{}, no_turn_limit);
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  EXPECT_EQ(ref->knots(), 88);
  EXPECT_FALSE(ref->has_velocity);
  EXPECT_LT((ref->p.front() - p.frontend.path.front()).norm(), 1e-12);
  EXPECT_LT((ref->p.back() - p.frontend.path.back()).norm(), 1e-12);
  for (int k = 0; k < ref->knots(); ++k) {
    const int j = ref->polytope[k];
    EXPECT_TRUE(p.corridor.polytopes[j].contains(ref->p[k], 1e-9)) << k;
    if (k > 0) {
      EXPECT_GE(j, ref->polytope[k - 1]);
      EXPECT_LE((ref->p[k] - ref->p[k - 1]).norm(), 1.8 * 0.1 + 1e-9) << k;
    }
  }
  EXPECT_EQ(ref->polytope.front(), 0);
  EXPECT_EQ(ref->polytope.back(), 1);
}

// The turn-limited speed profile: the trapezoid on a straight path; at a 90 degree corner seen
// over 1 m chords (curvature (pi / 2) / 1 m) at most sqrt(2 / (pi / 2)) = 1.128 m/s; speed
// changes within a_max everywhere; time and arc length are inverse functions.
TEST(AltroReference, PathTimingSlowsForTurnsWithinTheAccelerationLimit) {
  const double vc = 1.8, a = 2.0;
  const PathTiming straight({{0, 0, 1}, {10, 0, 1}}, vc, a, 1.0);
  EXPECT_NEAR(straight.duration(), 10 / vc + vc / a, 1e-3);
  EXPECT_NEAR(straight.arc_length_at(straight.duration() / 2), 5.0, 1e-3);
  const std::vector<Eigen::Vector3d> bend = {{1, 1, 1.5}, {9, 1, 1.5}, {9, 7, 1.5}};
  const PathTiming flat(bend, vc, a, 0.0), turning(bend, vc, a, 1.0);
  EXPECT_NEAR(flat.duration(), 14 / vc + vc / a, 1e-3);
  EXPECT_GT(turning.duration(), flat.duration() + 0.2);
  const double corner_speed_limit = std::sqrt(a / (M_PI / 2));
  const double h = 0.01;
  const double at_corner = turning.time_at(8.0);
  const double corner_speed =
      (turning.arc_length_at(at_corner + h) - turning.arc_length_at(at_corner - h)) / (2 * h);
  EXPECT_LT(corner_speed, corner_speed_limit + 0.01);
  EXPECT_GT(corner_speed, 0.9 * corner_speed_limit);
  // Mean speeds over 0.2 s windows (the table is linear in time within each 1 cm slice).
  auto mean_speed = [&](double t) {
    return (turning.arc_length_at(t + 0.1) - turning.arc_length_at(t - 0.1)) / 0.2;
  };
  for (double t = 0.1; t + 0.1 + h <= turning.duration(); t += h) {
    EXPECT_LE(mean_speed(t), vc + 1e-6) << t;
    EXPECT_LE(std::abs(mean_speed(t + h) - mean_speed(t)), a * h + 0.005) << t;
  }
  for (double s : {0.0, 2.5, 8.0, 13.9})
    EXPECT_NEAR(turning.arc_length_at(turning.time_at(s)), s, 1e-9) << s;
}

// A rest-to-rest plan within both limits keeps its own clock, and sparse states (one per
// constant-acceleration primitive) are interpolated exactly.
TEST(AltroReference, SparseKinodynamicStatesAreInterpolatedExactlyForConstantAcceleration) {
  Problem1 p = straight_problem();
  const double a = 1.5;  // 1 s at +a, then 1 s at -a: x = 1 + a t^2 / 2, then symmetric
  auto x_at = [&](double t) {
    return t <= 1 ? 1 + 0.5 * a * t * t : 2.5 - 0.5 * a * (2 - t) * (2 - t);
  };
  auto v_at = [&](double t) { return t <= 1 ? a * t : a * (2 - t); };
  for (int i = 0; i <= 2; ++i)
    p.frontend.states.push_back(timed(i, {x_at(i), 1, 1.5}, {v_at(i), 0, 0}));
  p.frontend.duration_s = 2.0;
  AltroHorizonOptions own_clock;  // the plan is slower than the pace: keep its clock
  own_clock.kinodynamic_pace = 0;
  const auto ref = build_altro_reference(p.frontend, p.corridor, RobotLimits{}, own_clock);
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  ASSERT_EQ(ref->knots(), 21);
  EXPECT_TRUE(ref->has_velocity);
  for (int k = 0; k < ref->knots(); ++k) {
    const double t = 0.1 * k;
    EXPECT_NEAR(ref->p[k].x(), x_at(t), 1e-9) << k;
    EXPECT_NEAR(ref->v[k].x(), v_at(t), 1e-9) << k;
  }
}

// MPL stops in the goal region at full speed: x = 1 + a t^2 / 2 ends at 3 m/s. The retimed
// reference follows the same path, never beyond its end, and brakes to rest there at no more
// than a_max; the horizon grows by about v_end / (2 a_max).
TEST(AltroReference, PlanEndingAtSpeedBrakesToRestAlongItsPath) {
  Problem1 p = straight_problem();
  const double a = 1.5;
  for (int i = 0; i <= 2; ++i)
    p.frontend.states.push_back(timed(i, {1 + 0.5 * a * i * i, 1, 1.5}, {a * i, 0, 0}));
  p.frontend.duration_s = 2.0;
  const RobotLimits limits;
  AltroHorizonOptions own_clock;  // below the pace at first: keep the plan's clock there
  own_clock.kinodynamic_pace = 0;
  const auto ref = build_altro_reference(p.frontend, p.corridor, limits, own_clock);
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  EXPECT_NEAR(ref->duration(), 2.0 + 3.0 / (2 * limits.a_max), 0.15);
  EXPECT_EQ(ref->v.back(), Eigen::Vector3d::Zero());
  EXPECT_EQ(ref->p.back(), p.frontend.states.back().p);
  for (int k = 1; k < ref->knots(); ++k) {
    EXPECT_GE(ref->p[k].x(), ref->p[k - 1].x() - 1e-12) << k;
    EXPECT_LE(ref->p[k].x(), 4.0 + 1e-12) << k;
    EXPECT_LE(ref->v[k].norm(), limits.v_max + 1e-9) << k;
    EXPECT_LE((ref->v[k] - ref->v[k - 1]).norm() / ref->dt, limits.a_max * 1.1) << k;
  }
  // Before the braking starts (s_left >= v^2 / (2 a_max)) the clock is the plan's.
  EXPECT_NEAR(ref->p[5].x(), 1 + 0.5 * a * 0.25, 1e-9);
}

// Every knot inside its corridor (some polytope), below v_max, thrusts within the rotor bounds,
// unit quaternions; and the Trajectory passes through the knots.
void expect_feasible_solution(const Problem1& p, const AltroSolution& s) {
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

TEST(Altro, StraightCorridorConvergesFeasibleAndArrives) {
  const Problem1 p = straight_problem();
  const AltroBackEnd altro{AltroOptions{}};
  const AltroSolution s = altro.solve(p.request());
  const BackEndResult& r = s.result;
  ASSERT_EQ(r.status, BackEndStatus::solved) << r.reason;
  EXPECT_LT(r.max_violation, 1e-3);
  EXPECT_GT(r.iterations, 0);
  expect_feasible_solution(p, s);
  const double T = r.trajectory.duration();
  EXPECT_LT((r.trajectory.position(T) - p.frontend.path.back()).norm(), 0.1);
  EXPECT_LT(r.trajectory.velocity(T).norm(), 0.2);
  // Geometric rule: 10 m at 0.7 v_max = 2.1 m/s plus 1.05 s to speed up and slow down.
  EXPECT_NEAR(T, 10 / 2.1 + 2.1 / 2.0, 0.1 + 1e-9);
  // It flies: halfway through it is near cruise speed along +x.
  EXPECT_GT(r.trajectory.velocity(T / 2).x(), 1.4);
}

TEST(Altro, BendStaysInsideThePolytopesAtTheKnots) {
  const Problem1 p = bend_problem();
  const AltroBackEnd altro{AltroOptions{}};
  const AltroSolution s = altro.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  expect_feasible_solution(p, s);
  const double T = s.result.trajectory.duration();
  EXPECT_LT((s.result.trajectory.position(T) - p.frontend.path.back()).norm(), 0.1);
}

// A path that bulges up to z = 2.0 under a ceiling at z = 1.7: the tracking optimum breaks the
// ceiling, so the augmented Lagrangian has to hold it down.
TEST(Altro, AugmentedLagrangianEnforcesTheCorridorAgainstTracking) {
  Problem1 p = straight_problem();
  p.frontend.path = {{1, 1, 1.5}, {6, 1, 2.0}, {11, 1, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 1.0}, {11.5, 1.5, 1.7})};
  AltroOptions tracking;  // follows the bulge closely enough to break the ceiling by > 0.1 m
  tracking.weights.position = 1;
  tracking.corridor_tolerance = 1e-3;  // held to the millimetre here
  AltroOptions weak = tracking;
  weak.penalty.initial = 1e-4;  // constraints barely priced, never updated
  weak.max_outer_iterations = 1;
  const AltroSolution loose = AltroBackEnd{weak}.solve(p.request());
  EXPECT_GT(loose.result.max_violation, 0.1) << "the test needs an active corridor";
  EXPECT_NE(loose.result.status, BackEndStatus::solved);

  const AltroSolution s = AltroBackEnd{tracking}.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  EXPECT_LT(s.result.max_violation, 1e-3);
  expect_feasible_solution(p, s);
  double top = 0;
  for (const auto& x : s.states) top = std::max(top, x.body.p.z());
  const double ceiling = 1.7 - AltroOptions{}.corridor_margin;  // the knots keep the margin
  EXPECT_GT(top, ceiling - 0.01) << "it should ride the ceiling, not avoid it";
  EXPECT_LT(top, ceiling + 1e-3);
}

// Violations are judged per kind: a knot 5 mm past its margin-shifted face is a corridor
// violation of 5 mm (still 4.5 cm inside the box itself), a knot at 3.002 m/s a limit violation of
// 2 mm/s; the start knot never counts.
TEST(AltroConstraints, CorridorAndLimitViolationsAreSeparate) {
  const std::vector<Polytope> polytopes = {box({0, 0, 0}, {10, 2, 2})};
  AltroBounds bounds;
  bounds.thrust_max = 7.75;
  bounds.v_max = 3;
  bounds.corridor_margin = 0.05;
  std::vector<AltroState> X(3);
  for (auto& x : X) {
    x.body.p = {5, 1, 1};
    x.thrust.setConstant(3.7);
  }
  X[0].body.p = {5, 1, 1.99};  // the start: outside the margin, but fixed
  X[1].body.p = {5, 1, 2 - 0.05 + 0.005};
  X[2].body.v = {3.002, 0, 0};
  const AltroConstraints c(polytopes, {0, 0, 0}, {{1, 1, 1}, {9, 1, 1}}, bounds, AltroPenalty{});
  const AltroViolation v = c.violation(X);
  EXPECT_NEAR(v.corridor, 0.005, 1e-12);
  EXPECT_NEAR(v.limits, 0.002, 1e-12);
  EXPECT_NEAR(c.max_violation(X), 0.005, 1e-12);
}

// A kinodynamic plan that asks for 5.25 m/s on a 3 m/s robot: the reference is retimed to the
// speed limit (the horizon grows), and the speed bound holds at every knot.
TEST(Altro, KinodynamicReferenceUsesItsDurationAndSpeedBoundHolds) {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  const double T = 5.0, L = 14.0;
  for (int i = 0; i <= 50; ++i) {
    const double t = T * i / 50.0;
    // Smooth rest-to-rest s(t) = L (10 r^3 - 15 r^4 + 6 r^5): peak speed 1.875 L / T = 5.25 m/s.
    const double r = t / T;
    const double sx = L * (10 * std::pow(r, 3) - 15 * std::pow(r, 4) + 6 * std::pow(r, 5));
    const double vx = L / T * (30 * r * r - 60 * r * r * r + 30 * std::pow(r, 4));
    p.frontend.states.push_back(timed(t, {1 + sx, 1, 1.5}, {vx, 0, 0}));
  }
  p.frontend.duration_s = T;
  p.frontend.path = {{1, 1, 1.5}, {1 + L, 1, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 1.0}, {L + 1.5, 1.5, 2.0})};
  const AltroSolution s = AltroBackEnd{AltroOptions{}}.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  // Retimed to v_max: 14 m cannot be flown in 5 s at 3 m/s.
  EXPECT_GT(s.result.trajectory.duration(), L / RobotLimits{}.v_max);
  expect_feasible_solution(p, s);
  double top = 0;
  for (const auto& x : s.states) top = std::max(top, x.body.v.norm());
  EXPECT_GT(top, 2.9) << "the speed bound should be active";
}

// With a turn window the retimed reference changes speed within a_max: a plan that jumps to
// 3 m/s at once ramps up instead (and still ends at rest at the plan's end).
TEST(AltroReference, RetimingSoftensAPlansSpeedStepToAMax) {
  FrontEndResult plan;
  plan.status = FrontEndStatus::solved;
  for (int i = 0; i <= 30; ++i) {
    const double t = 0.1 * i;
    const double z = std::min(1.0 + 3.0 * t, 6.0);
    plan.states.push_back(timed(t, {1, 1, z}, {0, 0, i > 0 && z < 6.0 ? 3.0 : 0.0}));
  }
  plan.duration_s = 3.0;
  plan.path = {{1, 1, 1}, {1, 1, 6}};
  Corridor corridor;
  corridor.path = plan.path;
  corridor.polytopes = {box({0.5, 0.5, 0.5}, {1.5, 1.5, 6.5})};
  const RobotLimits limits;
  const auto ref = build_altro_reference(plan, corridor, limits, {});
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  double top = 0;
  for (int k = 1; k < ref->knots(); ++k) {
    EXPECT_LE((ref->v[k] - ref->v[k - 1]).norm(), limits.a_max * ref->dt + 0.05) << k;
    top = std::max(top, ref->v[k].norm());
  }
  EXPECT_GT(top, 2.5);  // it still flies the plan's speed where it can
  EXPECT_LT((ref->p.back() - Eigen::Vector3d(1, 1, 6)).norm(), 1e-9);
}

// SST and Dispersion plans crawl (0.9-1 m/s on a 3 m/s robot) and may rest on the way. With a
// pace the reference keeps the plan's path but flies it at least at the pace where the limits
// allow, skips the rest, and still changes speed within a_max and ends at rest at the plan's end;
// without one, or for a plan that does not crawl, it keeps the plan's clock, rest included.
TEST(AltroReference, SlowPlanIsFlownAtThePaceAndItsRestIsSkipped) {
  Problem1 p = straight_problem();
  for (int i = 0; i <= 100; ++i) {  // 1 m/s for 4 s, at rest for 2 s, 1 m/s for 4 s
    const double t = 0.1 * i;
    const double x = t <= 4 ? 1 + t : (t <= 6 ? 5 : 5 + (t - 6));
    const bool resting = t > 4 - 1e-9 && t < 6 + 1e-9;
    p.frontend.states.push_back(timed(t, {x, 1, 1.5}, {resting ? 0.0 : 1.0, 0, 0}));
  }
  p.frontend.duration_s = 10;
  const RobotLimits limits;
  AltroHorizonOptions paced;
  paced.kinodynamic_pace = 0.7;
  const auto ref = build_altro_reference(p.frontend, p.corridor, limits, paced);
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  const double pace = 0.7 * limits.v_max;
  // 8 m at 2.1 m/s, from 1 m/s at the start, braking to rest at the end: about 5 s.
  EXPECT_LT(ref->duration(), 8 / pace + 1.5);
  EXPECT_GT(ref->duration(), 8 / pace);
  double top = 0;
  for (int k = 1; k < ref->knots(); ++k) {
    EXPECT_GE(ref->p[k].x(), ref->p[k - 1].x() - 1e-12) << k;
    EXPECT_NEAR(ref->p[k].y(), 1, 1e-12) << k;
    EXPECT_LE(ref->v[k].norm(), pace + 1e-9) << k;
    EXPECT_LE((ref->v[k] - ref->v[k - 1]).norm(), limits.a_max * ref->dt + 0.05) << k;
    top = std::max(top, ref->v[k].norm());
  }
  EXPECT_GT(top, pace - 0.05);
  EXPECT_EQ(ref->p.back(), p.frontend.states.back().p);
  EXPECT_EQ(ref->v.back(), Eigen::Vector3d::Zero());

  AltroHorizonOptions own_clock;
  own_clock.kinodynamic_pace = 0;
  const auto slow = build_altro_reference(p.frontend, p.corridor, limits, own_clock);
  ASSERT_TRUE(slow.ok()) << slow.error().message;
  EXPECT_GT(slow->duration(), 10.0);  // the rest is kept, and braking at the end adds a little
  AltroHorizonOptions not_crawling = paced;  // 0.8 m/s on average is not below 0.2 v_max
  not_crawling.crawl_fraction = 0.2;
  const auto own = build_altro_reference(p.frontend, p.corridor, limits, not_crawling);
  ASSERT_TRUE(own.ok()) << own.error().message;
  EXPECT_NEAR(own->duration(), slow->duration(), 1e-9);
}

// A crawling plan (1 m/s along x) that wiggles across its course every 1.2 m by +-10 cm, as SST's
// chains of short controls and Dispersion's lattice primitives do, in a box that holds the wiggle.
Problem1 wiggling_slow_plan() {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  const double kPi = 3.14159265358979323846, wave = 1.2, amplitude = 0.1, L = 8;
  for (int i = 0; i <= 160; ++i) {
    const double t = 0.05 * i, k = 2 * kPi / wave;
    // The wiggle grows over the first metre and fades over the last (the ends at x = 1 and 9).
    const double ramp = std::min({1.0, t, L - t});
    const double ramp_rate = t < 1 ? 1.0 : (t > L - 1 ? -1.0 : 0.0);
    const double y_rate = amplitude * (ramp_rate * std::sin(k * t) + ramp * k * std::cos(k * t));
    p.frontend.states.push_back(
        timed(t, {1 + t, 1 + ramp * amplitude * std::sin(k * t), 1.5}, {1, y_rate, 0}));
  }
  p.frontend.duration_s = L;
  p.frontend.path = {{1, 1, 1.5}, {9, 1, 1.5}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 1.0}, {9.5, 1.5, 2.0})};
  return p;
}

// The paced turn window: the half-metre turn window reads a crawling plan's every wiggle as a turn
// and holds its pace down; measured over the default 3 m the wiggles are not turns, so the same
// path is flown in less time, still within v_max and a_max, along the plan's own points and ending
// at its end.
TEST(AltroReference, PacedTurnWindowFliesAWigglingSlowPlanFaster) {
  const Problem1 p = wiggling_slow_plan();
  const RobotLimits limits;
  const AltroHorizonOptions paced_window;  // the defaults
  AltroHorizonOptions half_metre;
  half_metre.paced_turn_window = half_metre.turn_window;  // the window before it had its own
  ASSERT_GT(paced_window.paced_turn_window, half_metre.paced_turn_window);
  const auto slow = build_altro_reference(p.frontend, p.corridor, limits, half_metre);
  const auto fast = build_altro_reference(p.frontend, p.corridor, limits, paced_window);
  ASSERT_TRUE(slow.ok()) << slow.error().message;
  ASSERT_TRUE(fast.ok()) << fast.error().message;
  // 8 m at the 2.1 m/s pace plus ramps is about 5 s; the wiggles held the half-metre one
  // to 6.6 s.
  EXPECT_LT(fast->duration(), 0.85 * slow->duration());
  EXPECT_LT(fast->duration(), 8 / 2.1 + 1.5);
  for (int k = 1; k < fast->knots(); ++k) {
    EXPECT_LE(fast->v[k].norm(), limits.v_max + 1e-9) << k;
    // Speed (not direction: the wiggles are what ALTRO's loose tracking cuts) within a_max.
    EXPECT_LE(std::abs(fast->v[k].norm() - fast->v[k - 1].norm()), limits.a_max * fast->dt + 0.05)
        << k;
    EXPECT_GE(fast->p[k].x(), fast->p[k - 1].x() - 1e-12) << k;         // forwards along the plan
    const double kPi = 3.14159265358979323846, t = fast->p[k].x() - 1;  // the plan's own point
    const double ramp = std::min({1.0, t, 8 - t});
    EXPECT_NEAR(fast->p[k].y(), 1 + ramp * 0.1 * std::sin(2 * kPi / 1.2 * t), 2e-3) << k;
  }
  EXPECT_EQ(fast->p.back(), p.frontend.states.back().p);
  EXPECT_EQ(fast->v.back(), Eigen::Vector3d::Zero());

  // ALTRO flies it in that shorter time within the thrust, speed and corridor limits.
  AltroOptions options;
  options.horizon = paced_window;
  const AltroSolution s = AltroBackEnd{options}.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  EXPECT_NEAR(s.result.trajectory.duration(), fast->duration(), 1e-9);
  expect_feasible_solution(p, s);
}

// Plans that do not crawl (MPL's, at 1.6-2.5 m/s) and geometric paths never see the paced window.
TEST(AltroReference, PacedTurnWindowLeavesPlansThatDoNotCrawlAlone) {
  Problem1 p = wiggling_slow_plan();
  AltroHorizonOptions narrow, wide;
  narrow.paced_turn_window = 0.5;
  wide.paced_turn_window = 5.0;
  narrow.crawl_fraction = wide.crawl_fraction = 0.2;  // 1 m/s is not below 0.2 v_max
  const RobotLimits limits;
  const auto a = build_altro_reference(p.frontend, p.corridor, limits, narrow);
  const auto b = build_altro_reference(p.frontend, p.corridor, limits, wide);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->p, b->p);
  EXPECT_EQ(a->v, b->v);
  narrow.crawl_fraction = wide.crawl_fraction = 0.5;  // it crawls: the window now matters
  const auto c = build_altro_reference(p.frontend, p.corridor, limits, narrow);
  const auto d = build_altro_reference(p.frontend, p.corridor, limits, wide);
  ASSERT_TRUE(c.ok() && d.ok());
  EXPECT_NE(c->knots(), d->knots());

  const Problem1 bend = bend_problem();  // geometric: timed by PathTiming with turn_window
  const auto e = build_altro_reference(bend.frontend, bend.corridor, limits, narrow);
  const auto f = build_altro_reference(bend.frontend, bend.corridor, limits, wide);
  ASSERT_TRUE(e.ok() && f.ok());
  EXPECT_EQ(e->p, f->p);
}

// A smooth rest-to-rest plan: 8 m along x and 1.5 m up in 6 s (quintic profiles), peak 2.5 m/s.
Problem1 smooth_plan_problem() {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  const double T = 6.0;
  const Eigen::Vector3d start(1, 1, 1), travel(8, 0, 1.5);
  for (int i = 0; i <= 60; ++i) {
    const double t = T * i / 60.0, r = t / T;
    const double s = 10 * std::pow(r, 3) - 15 * std::pow(r, 4) + 6 * std::pow(r, 5);
    const double ds = (30 * r * r - 60 * r * r * r + 30 * std::pow(r, 4)) / T;
    p.frontend.states.push_back(timed(t, start + s * travel, ds * travel));
  }
  p.frontend.duration_s = T;
  p.frontend.path = {start, start + travel};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 0.5}, {9.5, 1.5, 3.0})};
  return p;
}

// Differential flatness on a circle flown at constant speed (r = 2 m, 2 m/s, yaw fixed): the flat
// states give back the circle's acceleration (centripetal 2 m/s^2) and jerk (2 m/s^3) through the
// solver's own dynamics, and keep the collective thrust constant.
TEST(AltroInitialGuess, FlatStatesReproduceTheAccelerationAndJerkOfACircle) {
  const double r = 2, omega = 1, dt = 0.1;
  AltroReference ref;
  ref.dt = dt;
  for (int k = 0; k <= 63; ++k) {
    const double th = omega * k * dt;
    ref.p.push_back(Eigen::Vector3d(5 + r * std::cos(th), 5 + r * std::sin(th), 2));
    ref.v.push_back(r * omega * Eigen::Vector3d(-std::sin(th), std::cos(th), 0));
  }
  ref.has_velocity = true;
  const QuadrotorParams P;
  std::vector<AltroState> X;
  std::vector<Eigen::Vector4d> U;
  flat_reference(ref, P, 0, P.rotor_max_thrust(), X, U);
  ASSERT_EQ(X.size(), ref.p.size());
  ASSERT_EQ(U.size() + 1, X.size());
  const AltroDynamics dyn(P, dt, 4);
  for (int k = 3; k + 3 < ref.knots(); ++k) {
    const double th = omega * k * dt;
    const Eigen::Vector3d a = -r * omega * omega * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
    const Eigen::Vector3d j =
        r * std::pow(omega, 3) * Eigen::Vector3d(std::sin(th), -std::cos(th), 0);
    EXPECT_LT((dyn.acceleration(X[k]) - a).norm(), 0.02) << k;
    EXPECT_LT((dyn.jerk(X[k], U[k]) - j).norm(), 0.05) << k;
    EXPECT_NEAR(X[k].thrust.sum(), P.mass * std::sqrt(4 + P.gravity * P.gravity), 1e-2) << k;
    EXPECT_NEAR(X[k].body.q.norm(), 1, 1e-12) << k;
  }
}

// The seed follows the plan: the LQR-tracked rollout of the flat states stays within centimetres
// of the plan (hovering stays metres away), and the solve started from it converges.
TEST(AltroInitialGuess, TrackedRolloutFollowsTheKinodynamicPlanAndSeedsTheSolve) {
  const Problem1 p = smooth_plan_problem();
  AltroHorizonOptions own_clock;
  own_clock.kinodynamic_pace = 0;
  const auto ref = build_altro_reference(p.frontend, p.corridor, RobotLimits{}, own_clock);
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  const QuadrotorParams P;
  const AltroDynamics dyn(P, ref->dt, 4);
  std::vector<AltroState> X_flat, X(ref->knots());
  std::vector<Eigen::Vector4d> U_flat, U;
  flat_reference(*ref, P, 0, P.rotor_max_thrust(), X_flat, U_flat);
  X[0].body.p = ref->p[0];
  X[0].thrust.setConstant(P.hover_thrust());
  tracked_rollout(dyn, X_flat, U_flat, 0, P.rotor_max_thrust(), X, U);
  ASSERT_EQ(X.size(), ref->p.size());
  double worst = 0;
  for (int k = 0; k < ref->knots(); ++k) {
    ASSERT_TRUE(X[k].body.p.allFinite()) << k;
    worst = std::max(worst, (X[k].body.p - ref->p[k]).norm());
    EXPECT_GE(X[k].thrust.minCoeff(), -1e-9) << k;
    EXPECT_LE(X[k].thrust.maxCoeff(), P.rotor_max_thrust() + 1e-9) << k;
  }
  EXPECT_LT(worst, 0.03);

  AltroOptions options;
  options.horizon = own_clock;
  const AltroSolution seeded = AltroBackEnd{options}.solve(p.request());
  ASSERT_EQ(seeded.result.status, BackEndStatus::solved) << seeded.result.reason;
  EXPECT_TRUE(seeded.seeded);
  expect_feasible_solution(p, seeded);
  options.seed_from_plan = false;
  const AltroSolution hover = AltroBackEnd{options}.solve(p.request());
  ASSERT_EQ(hover.result.status, BackEndStatus::solved) << hover.result.reason;
  EXPECT_FALSE(hover.seeded);
  // The same problem, so nearly the same optimum, reached in no more iterations from the plan.
  EXPECT_LE(seeded.result.iterations, hover.result.iterations);
  EXPECT_LT(std::abs(seeded.result.cost - hover.result.cost), 0.05 * hover.result.cost);
}

// Geometric paths keep the hover start.
TEST(AltroInitialGuess, GeometricPathsStartFromHover) {
  const Problem1 p = straight_problem();
  const AltroSolution s = AltroBackEnd{AltroOptions{}}.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  EXPECT_FALSE(s.seeded);
}

// An input step the rotors cannot follow: a plan that jumps to 3 m/s upwards immediately.
TEST(Altro, ThrustBoundsHoldWhenTheReferenceAsksForMore) {
  Problem1 p;
  p.frontend.status = FrontEndStatus::solved;
  for (int i = 0; i <= 30; ++i) {
    const double t = 0.1 * i;
    const double z = std::min(1.0 + 3.0 * t, 6.0);
    p.frontend.states.push_back(timed(t, {1, 1, z}, {0, 0, i > 0 && z < 6.0 ? 3.0 : 0.0}));
  }
  p.frontend.duration_s = 3.0;
  p.frontend.path = {{1, 1, 1}, {1, 1, 6}};
  p.corridor.path = p.frontend.path;
  p.corridor.polytopes = {box({0.5, 0.5, 0.5}, {1.5, 1.5, 6.5})};
  AltroOptions cheap_rates;  // thrust may change fast, so the bound is what stops it
  cheap_rates.weights.thrust_rate = 1e-6;
  cheap_rates.horizon.turn_window = 0;  // keep the plan's step (the retiming would soften it)
  cheap_rates.horizon.kinodynamic_pace = 0;
  cheap_rates.weights.velocity = 1;  // and track its velocity closely
  const AltroSolution s = AltroBackEnd{cheap_rates}.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  expect_feasible_solution(p, s);
  double top = 0;
  for (const auto& x : s.states) top = std::max(top, x.thrust.maxCoeff());
  EXPECT_GT(top, 0.95 * QuadrotorParams{}.rotor_max_thrust()) << "thrust bound should be active";
}

// The output is what the vehicle flies: between the knots it matches a fine integration of the
// same dynamics (thrust ramps included) in position, velocity, acceleration and jerk, and
// acceleration is continuous across knots (no thrust steps).
TEST(AltroTrajectory, IsTheFlownDynamicsBetweenKnots) {
  const Problem1 p = bend_problem();
  AltroOptions fast_corner;  // the trapezoid's clock: takes the corner at speed, thrusts ramp fast
  fast_corner.horizon.turn_window = 0;
  const AltroSolution s = AltroBackEnd{fast_corner}.solve(p.request());
  ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
  const Trajectory& traj = s.result.trajectory;
  const QuadrotorParams P;
  const int substeps = 50;
  const AltroDynamics fine(P, s.dt / substeps);
  double worst_p = 0, worst_v = 0, worst_a = 0, worst_j = 0, largest_rate = 0;
  for (size_t k = 0; k < s.thrust_rates.size(); ++k) {
    AltroState x = s.states[k];
    const Eigen::Vector4d& rate = s.thrust_rates[k];
    largest_rate = std::max(largest_rate, rate.cwiseAbs().maxCoeff());
    for (int i = 0; i < substeps; ++i) {
      const double t = (k + static_cast<double>(i) / substeps) * s.dt + 1e-12;
      worst_p = std::max(worst_p, (traj.position(t) - x.body.p).norm());
      worst_v = std::max(worst_v, (traj.velocity(t) - x.body.v).norm());
      worst_a = std::max(worst_a, (traj.acceleration(t) - fine.acceleration(x)).norm());
      worst_j = std::max(worst_j, (traj.jerk(t) - fine.jerk(x, rate)).norm());
      x = fine.step(x, rate);
    }
    if (k > 0) {
      const double tk = k * s.dt;
      EXPECT_LT((traj.acceleration(tk - 1e-9) - traj.acceleration(tk + 1e-9)).norm(), 1e-6) << k;
    }
  }
  EXPECT_GT(largest_rate, 1.0) << "the test needs ramping thrusts";
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_v, 1e-5);
  EXPECT_LT(worst_a, 1e-3);
  EXPECT_LT(worst_j, 0.05);
}

TEST(Altro, SameInputSameResult) {
  const Problem1 p = bend_problem();
  const AltroBackEnd altro{AltroOptions{}};
  const AltroSolution a = altro.solve(p.request()), b = altro.solve(p.request());
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  EXPECT_EQ(a.result.cost, b.result.cost);
  for (size_t k = 0; k < a.states.size(); ++k) EXPECT_EQ(a.states[k].body.p, b.states[k].body.p);
}

TEST(Altro, InfeasibleInputsAreClearFailures) {
  AltroBackEnd altro{AltroOptions{}};
  auto expect_invalid = [&](const Problem1& p, const char* what) {
    const BackEndResult r = altro.optimize(p.request());
    EXPECT_EQ(r.status, BackEndStatus::invalid_input) << what;
    EXPECT_FALSE(r.reason.empty()) << what;
    EXPECT_TRUE(r.trajectory.empty()) << what;
  };
  Problem1 p = straight_problem();
  p.corridor.polytopes.clear();
  expect_invalid(p, "empty corridor");

  p = straight_problem();
  p.frontend.path[1].x() = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(p, "NaN path");

  p = straight_problem();
  p.frontend.path = {p.frontend.path[0], p.frontend.path[0]};
  expect_invalid(p, "zero-length path (zero duration)");

  p = straight_problem();
  p.frontend.path.clear();
  expect_invalid(p, "empty path");

  p = straight_problem();
  p.frontend.states = {timed(0, {1, 1, 1.5}, {0, 0, 0}), timed(1, {2, 1, 1.5}, {0, 0, 0})};
  p.frontend.duration_s = 0;
  expect_invalid(p, "zero kinodynamic duration");
  p.frontend.duration_s = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(p, "NaN kinodynamic duration");

  p = straight_problem();
  p.corridor.polytopes[0].b[0] = std::numeric_limits<double>::infinity();
  expect_invalid(p, "non-finite polytope");

  BackEndRequest none;
  EXPECT_EQ(altro.optimize(none).status, BackEndStatus::invalid_input);
}

// A corridor that stops 5 m short of the goal: no feasible trajectory reaches it, so the result
// must not be `solved`, and the solve ends by its caps.
TEST(Altro, CorridorThatMissesTheGoalIsNotSolved) {
  Problem1 p = straight_problem();
  p.corridor.polytopes = {box({0.5, 0.5, 1.0}, {6.0, 1.5, 2.0})};
  p.corridor.path = {};
  AltroBackEnd altro{AltroOptions{}};
  const BackEndResult r = altro.optimize(p.request());
  EXPECT_NE(r.status, BackEndStatus::solved);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_LE(r.iterations, AltroOptions{}.max_iterations);
  EXPECT_FALSE(r.trajectory.empty());  // the best attempt is still returned for viewing
}

TEST(Altro, RegisteredByName) {
  auto made = make_backend("altro", {{"dt", 0.05}});
  ASSERT_TRUE(made.ok()) << made.error().message;
  const Problem1 p = straight_problem();
  const BackEndResult r = (*made)->optimize(p.request());
  EXPECT_EQ(r.status, BackEndStatus::solved) << r.reason;
  // dt = 0.05 doubles the knots of the default spacing: 10 / 2.1 + 1.05 = 5.81 s -> 117.
  EXPECT_NEAR(r.trajectory.duration(), 5.85, 1e-9);
  EXPECT_EQ(r.trajectory.pieces(), 117);
  EXPECT_FALSE(make_backend("altro", {{"no_such_knob", 1}}).ok());
}

TEST(Altro, ParamsResolveToTheDefaults) {
  const auto values = resolve_params(AltroBackEnd::param_specs(), nullptr, "altro");
  ASSERT_TRUE(values.ok()) << values.error().message;
  AltroBackEnd altro(*values);
  EXPECT_EQ(altro.options().horizon.dt, 0.1);
  EXPECT_EQ(altro.options().constraint_tolerance, 1e-3);
  EXPECT_EQ(altro.options().corridor_tolerance, 0.01);
  EXPECT_EQ(altro.options().horizon.paced_turn_window, 3.0);
  EXPECT_EQ(altro.options().max_iterations, AltroOptions{}.max_iterations);
  nlohmann::json bad = {{"dt", 0}};
  EXPECT_FALSE(resolve_params(AltroBackEnd::param_specs(), bad, "altro").ok());
}

// The real corridor builder on small fixture maps: every solve is feasible at the knots.
TEST(Altro, SolvesCorridorsBuiltOnFixtureMaps) {
  const Eigen::Vector3d size(8, 5, 3);
  int checked = 0;
  for (uint64_t seed = 1; checked < 4 && seed < 40; ++seed) {
    const auto m = seed % 2 ? test::obstacle_map(seed, size, 12) : test::maze_map(seed, size, 2);
    Rng rng(seed * 7);
    const Eigen::Vector3d start = test::random_free_point(m.inflated, rng);
    const Eigen::Vector3d goal = test::random_free_point(m.inflated, rng);
    if ((goal - start).norm() < 4) continue;
    const auto path = test::grid_path(m.inflated, start, goal);
    if (!path) continue;
    auto corridor = build_corridor(m.inflated, *path);
    ASSERT_TRUE(corridor.ok()) << corridor.error().message;
    Problem1 p;
    p.frontend.status = FrontEndStatus::solved;
    p.frontend.path = *path;
    p.corridor = std::move(*corridor);
    SCOPED_TRACE(seed);
    const AltroSolution s = AltroBackEnd{AltroOptions{}}.solve(p.request());
    ASSERT_EQ(s.result.status, BackEndStatus::solved) << s.result.reason;
    expect_feasible_solution(p, s);
    EXPECT_LT(s.goal_error, 0.05);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

}  // namespace
}  // namespace mpb

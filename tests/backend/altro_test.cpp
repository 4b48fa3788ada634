#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "backend/altro_problems.hpp"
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

using namespace altro_test;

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

// ALTRO's reference and retiming (altro_reference.hpp, altro_retiming.hpp): the timing it gives a
// geometric path or a kinodynamic plan before the solve, the turn limits, the pace of slow plans
// and the paced turn window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "backend/altro_problems.hpp"
#include "mpbench/backend/altro.hpp"
#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/backend/altro_reference.hpp"
#include "mpbench/backend/altro_retiming.hpp"
#include "mpbench/corridor/corridor.hpp"

namespace mpb {
namespace {

using namespace altro_test;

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

}  // namespace
}  // namespace mpb

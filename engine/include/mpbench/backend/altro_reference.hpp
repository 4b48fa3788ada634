#pragma once
// What the ALTRO back-end tracks: the horizon (knot count at the fixed spacing dt), a reference
// position (and velocity, for kinodynamic front-ends) per knot, and the corridor polytope each
// knot must stay in. ALTRO does no time allocation (paper, section IV-B): the duration comes from
// the front-end, or for geometric paths from the path length and the speed limit.
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/result.hpp"
#include "mpbench/core/robot.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb {

struct AltroHorizonOptions {
  double dt = 0.1;               // s; fixed knot spacing (paper)
  double cruise_fraction = 0.7;  // geometric paths are flown at this share of v_max (off turns)
  // m; geometric paths slow down for turns measured over this much arc length (PathTiming,
  // altro_retiming.hpp); 0: the plain trapezoid.
  double turn_window = 0.5;
  // Kinodynamic plans that crawl (mean speed below crawl_fraction v_max) are flown at least at
  // kinodynamic_pace v_max where the plan is slower and the turns allow (PlanRetiming's pace);
  // other plans, or kinodynamic_pace 0: the plan's own clock wherever it is within the limits.
  double kinodynamic_pace = 0.7;
  double crawl_fraction = 0.5;
  // m; the turn window (as turn_window) of the plans flown at the pace: their paths change heading
  // with every control or primitive, which a half-metre window reads as turns (PlanRetiming).
  // MPL's plans, which do not crawl, keep turn_window.
  double paced_turn_window = 3.0;
  int max_knots = 1000;  // longer horizons are rejected as invalid input
  // Geometric paths: true gives the minimum-jerk spline through the waypoints on the trapezoid
  // clock (positions and velocities); false the polyline itself (positions only).
  bool smooth_geometric = false;   // measured: more jerk than the polyline (docs/altro.md)
  double smoothing_spacing = 1.0;  // m of arc length between the spline's points
};

struct AltroReference {
  double dt = 0.1;
  std::vector<Eigen::Vector3d> p;  // one per knot, knot 0 at t = 0
  std::vector<Eigen::Vector3d> v;  // reference velocity per knot (zero when not given)
  bool has_velocity = false;       // kinodynamic front-ends give velocities
  std::vector<int> polytope;       // corridor polytope index per knot
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // terminal target: the plan's last point

  int knots() const { return static_cast<int>(p.size()); }
  double duration() const { return dt * (knots() - 1); }
};

// Geometric rule: cruise speed v_c = cruise_fraction * v_max reached and left at a_max, slower in
// turns (PathTiming); with no turns T = L / v_c + v_c / a_max (or 2 sqrt(L / a_max) when the path
// is too short to reach v_c). The path is resampled along that arc-length profile, stretched to a
// whole number of knots. Kinodynamic rule: the plan's states, interpolated by cubic Hermite in p
// and v, on the plan's own clock slowed where the speed exceeds v_max or the turns ask for it,
// sped up to the pace where a crawling plan is slower, braking to rest at a_max over its end
// (altro_retiming.hpp); T is that retimed duration (the plan's duration_s when it already keeps
// every limit and the pace). Errors (invalid_argument) name the bad input: empty corridor, NaN,
// zero duration, ...
Result<AltroReference> build_altro_reference(const FrontEndResult& frontend,
                                             const Corridor& corridor, const RobotLimits& limits,
                                             const AltroHorizonOptions& options);

}  // namespace mpb

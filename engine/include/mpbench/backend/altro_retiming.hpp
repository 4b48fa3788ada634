#pragma once
// The clock of ALTRO's reference. Geometric paths (PathTiming): a speed profile along the path.
// Kinodynamic plans (PlanRetiming): the time a kinodynamic plan gives ALTRO, made flyable.
// Front-end plans (MPL, SST, Dispersion) bound each velocity component, not the speed, and stop
// anywhere in the goal region at full speed (MPL's end at 3-4.4 m/s); ALTRO flies a fixed horizon
// that must end at rest at the plan's end with |v| <= v_max. A retiming keeps the plan's path and
// changes its clock where needed: with tau the plan's time and t ALTRO's, dtau/dt = u / |v(tau)|
// for the speed profile
//   u(tau) = min(max(|v(tau)|, pace), v_max, sqrt(2 a_brake s_left(tau)))   (pace: crawling plans),
// s_left the arc length still to go. Where the plan is within both limits and at or above the pace
// time is unchanged; at
// the end the reference brakes to rest at a_brake along the plan's own path (no overshoot out of
// the corridor), which lengthens the horizon by about |v_end| / (2 a_brake).
#include <vector>

#include <Eigen/Core>

#include "mpbench/frontend/frontend.hpp"

namespace mpb {

// The plan's position and velocity between its states: cubic Hermite in p and v, exact for
// constant-acceleration primitives however sparse the states are. States must be in time order.
class PlanCurve {
 public:
  explicit PlanCurve(const std::vector<TimedState>& states) : s_(&states) {}
  double start() const { return s_->front().t; }
  double end() const { return s_->back().t; }
  // At plan time tau (clamped to [start, end]).
  void evaluate(double tau, Eigen::Vector3d& p, Eigen::Vector3d& v) const;

 private:
  const std::vector<TimedState>* s_;
};

// The point at arc length s along a polyline whose cumulative segment lengths are `cum`
// (clamped to its ends).
Eigen::Vector3d point_at_arc_length(const std::vector<Eigen::Vector3d>& path,
                                    const std::vector<double>& cum, double s);

// Speed profile of a geometric path, tabulated on arc length: the fastest one that starts and ends
// at rest, never exceeds v_cruise, changes speed at no more than a_max per metre travelled
// (v dv/ds <= a_max), and takes turns at v <= sqrt(a_max / kappa), kappa the path's turning
// measured over `turn_window` metres: the angle between the chords from s - w to s and from s to
// s + w, over their mean length. Why a window: grid paths zigzag in 0.1 m steps that the flight
// cuts, so vertex angles say nothing about the turn the vehicle flies; a metre-scale chord sees
// the corner itself (90 degrees over 1 m: 1.13 m/s at 2 m/s^2). ALTRO has no time allocation,
// and a reference that enters a tight turn at cruise speed forces the turn's jerk (~ v^5) into a
// fixed time; slowing down there is what a time allocation would do. turn_window = 0: no turn
// limit, the trapezoid T = L / v_c + v_c / a_max.
class PathTiming {
 public:
  PathTiming(const std::vector<Eigen::Vector3d>& path, double v_cruise, double a_max,
             double turn_window, double step = 0.01);
  double duration() const { return t_.back(); }
  double length() const { return s_.back(); }
  // Arc length reached at time t (clamped), and the time at which arc length s is reached.
  double arc_length_at(double t) const;
  double time_at(double s) const;

 private:
  std::vector<double> s_, t_;
};

class PlanRetiming {
 public:
  // How a plan's clock may change. turn_window > 0 caps u at PathTiming's turn limit
  // sqrt(a_brake / kappa) and then keeps u's changes within a_brake (the plan's own acceleration
  // steps, up to sqrt(3) a_max for per-axis bounds, are softened). A plan crawls when its mean
  // speed (length over duration) is below crawl_speed (m/s); a crawling plan has u raised to at
  // least `pace` (m/s) wherever it is slower (the limits above still apply), its rests skipped,
  // and its turns measured over paced_turn_window instead of turn_window: SST's and Dispersion's
  // plans average 0.6-1.6 m/s on a 3 m/s robot and are flown at the pace of a geometric path
  // instead of their own clock; MPL's (1.6-2.5 m/s) keep theirs. Why a window of their own: their
  // paths change heading with every control (SST's last 0.9-3.25 s, 0.7-2.6 m at 0.8 m/s) or
  // lattice primitive, and a half-metre window reads each change as a turn to slow down for, where
  // ALTRO's loose tracking cuts it (docs/altro.md, "Dev sweep 4").
  struct Options {
    double turn_window = 0;
    double pace = 0;
    double crawl_speed = 0;
    double paced_turn_window = 0;
    double step = 0.01;  // s of plan time between the tabulated points
  };
  PlanRetiming(const PlanCurve& plan, double v_max, double a_brake, const Options& options);
  double duration() const { return t_.back(); }  // the retimed horizon (s)
  // Plan time and the profile speed u (m/s) at retimed time t (clamped to [0, duration()]).
  void lookup(double t, double& tau, double& speed) const;

 private:
  std::vector<double> t_, tau_, speed_;
};

}  // namespace mpb

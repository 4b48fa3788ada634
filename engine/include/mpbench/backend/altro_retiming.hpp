#pragma once
// The time a kinodynamic plan gives ALTRO, made flyable. Front-end plans (MPL, SST, Dispersion)
// bound each velocity component, not the speed, and stop anywhere in the goal region at full
// speed (MPL's end at 3-4.4 m/s); ALTRO flies a fixed horizon that must end at rest at the plan's
// end with |v| <= v_max. A retiming keeps the plan's path and slows its clock where needed: with
// tau the plan's time and t ALTRO's, dtau/dt = u / |v(tau)| for the speed profile
//   u(tau) = min(|v(tau)|, v_max, sqrt(2 a_brake s_left(tau))),
// s_left the arc length still to go. Where the plan is within both limits time is unchanged; at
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

class PlanRetiming {
 public:
  // Tabulates the retiming on a grid of plan time `step` (s).
  PlanRetiming(const PlanCurve& plan, double v_max, double a_brake, double step = 0.01);
  double duration() const { return t_.back(); }  // the retimed horizon (s)
  // Plan time and its rate dtau/dt at retimed time t (clamped to [0, duration()]).
  void lookup(double t, double& tau, double& rate) const;

 private:
  std::vector<double> t_, tau_, rate_;
};

}  // namespace mpb

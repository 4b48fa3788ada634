#pragma once
// Per-trial trajectory metrics of the paper's Table II (section V-C) and the checks behind its
// "total success": integral of squared jerk, collision against the un-inflated map with the
// robot radius, and the speed and thrust limits. docs/simulator.md lists the conventions.
#include <vector>

#include "mpbench/core/robot.hpp"
#include "mpbench/map/voxel_map.hpp"
#include "mpbench/sim/clearance_map.hpp"
#include "mpbench/sim/simulator.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

// Integral over the whole trajectory of ||jerk||^2 dt, in m^2/s^5. Exact: each piece's jerk is
// a polynomial, integrated in closed form (sum_kl J_k . J_l T^(k+l+1) / (k+l+1)). This is the
// paper's "Avg. Traj. Jerk Sq. (m^2/s^5)" per trajectory (Table II averages it over successful
// trials); docs/simulator.md derives that from the paper's numbers.
double jerk_squared_integral(const Trajectory& t);

// sqrt(int ||jerk||^2 dt) / duration, in m/s^3.5: what the authors' published evaluation script
// computes (ljarin/kr_autonomous_flight action_planner/scripts/evaluate_traj_exp.py,
// computeJerk, a trapezoid at 0.01 s), kept to show that it is not what Table II reports.
double jerk_root_integral_per_duration(const Trajectory& t);

// One-shot check: builds a ClearanceMap (one distance transform) for this call only. A runner
// checking many trajectories on one map should keep a ClearanceMap and call its check().
CollisionReport check_collision(const Trajectory& t, const VoxelMap& uninflated,
                                double robot_radius, double max_step_m = 0.05);

// The flown path of a simulation (SimResult::samples, as a polyline) against the same map.
CollisionReport check_flown(const ClearanceMap& map, const SimResult& flight, double robot_radius,
                            double max_step_m = 0.05);

struct LimitReport {
  double max_speed = 0;         // m/s
  double max_acceleration = 0;  // m/s^2, reported but not checked (see within)
  double max_thrust = 0;        // N, collective, by differential flatness: m ||a + g e3||
  double min_thrust = 0;        // N
  // Speed <= v_max (1 + tolerance), thrust <= max_thrust (1 + tolerance) and thrust >=
  // min_thrust - tolerance * max_thrust. Acceleration does not count against a_max: both
  // back-ends bound thrust and speed (a_max is a front-end parameter), and thrust is what the
  // rotors must deliver.
  bool within(const RobotLimits& l, double tolerance = 0.01) const;
};

// Samples the trajectory at t = 0, dt, 2 dt, ... and at every piece boundary and the end.
LimitReport check_limits(const Trajectory& t, const RobotLimits& limits, double dt = 0.01);

}  // namespace mpb

#pragma once
// Flies a reference trajectory with the rigid-body quadrotor (dynamics/quadrotor.hpp) under the
// SE(3) tracking controller, and measures how well and at what energy it tracks (the paper's
// tracking error and "RPM^3" columns, section V-C). docs/simulator.md has the design notes.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/dynamics/quadrotor.hpp"
#include "mpbench/sim/se3_controller.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

struct SimOptions {
  // RK4 steps (and controller updates) per second. The step is shortened so that a whole number
  // of steps ends exactly at duration() + settle_s.
  double rate_hz = 500;
  // Extra time at the end holding the reference's final position (velocity, acceleration and
  // jerk zero). Counted in every metric.
  double settle_s = 0;
  // Record every n-th step in SimResult::samples (the final state is always recorded); 0
  // records only the first and final states. Metrics use every step whatever this is.
  int sample_stride = 1;
  // The flight counts as diverged, and stops, once ||p - p_ref|| exceeds this or the state
  // stops being finite.
  double divergence_error_m = 2.0;
  // Rotor speed lag (s): omega' = (omega_cmd - omega) / tau, integrated exactly over each step
  // and applied at the step's midpoint speed. 0 (the default) applies the commanded thrust at
  // once (an ideal actuator); ~0.03 s is typical of 250-class motors.
  double motor_time_constant_s = 0;
  Se3Gains gains;

  // "rate_hz must be in [500, 100000], got 100" or nothing.
  std::optional<std::string> invalid() const;
};

struct SimSample {
  double t = 0;                                           // s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            // m, flown position
  Eigen::Vector3d v = Eigen::Vector3d::Zero();            // m/s
  Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();        // m, reference position at t
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body to world
  // rad/s; the speeds applied from t to the next step (for the final sample: the last step's);
  // with a motor lag, the actual (midpoint) speeds, not the commanded ones.
  Eigen::Vector4d rotor_speed = Eigen::Vector4d::Zero();
};

struct SimResult {
  // The state at t = 0, every sample_stride-th step after it, and the final state.
  std::vector<SimSample> samples;
  // Mean and max of ||p - p_ref|| over the states at every step, t = 0 to the end inclusive.
  double mean_tracking_error_m = 0;
  double max_tracking_error_m = 0;
  // Mean over time of sum_i omega_i^3 with omega in rad/s, so in (rad/s)^3: each step's rotor
  // speeds are held for that step, so this is the exact time average of the commanded speeds.
  // Hovering with the default QuadrotorParams gives 4 * 1723^3 = 2.05e10, the magnitude of the
  // paper's "RPM^3 x 1e10" column; in revolutions per minute it would be (60 / 2 pi)^3 = 871
  // times larger.
  double mean_rotor_speed_cubed = 0;
  double flown_s = 0;  // simulated time; shorter than planned when diverged
  // Share of steps in which at least one commanded rotor thrust was clamped to its range.
  double saturated_fraction = 0;
  bool diverged = false;  // NaN or tracking error above divergence_error_m (or invalid options)
  std::string reason;     // why it diverged, empty otherwise
};

// Starts at the reference's initial state (position, velocity, and the attitude and body rate
// the controller wants there; at rest that is level hover). Rotor thrusts come from the
// controller's wrench through the inverse mixer, each clamped to [k omega_min^2, max_thrust/4];
// rotor speed omega = sqrt(f / k_thrust). Deterministic; allocates only the sample vector.
SimResult simulate(const Trajectory& reference, const QuadrotorParams& params,
                   const SimOptions& options = {});

// The reference the simulator feeds the controller at time t: the trajectory's p, v, a, j with
// zero yaw (the yaw reference is constant: a heading along the velocity would be undefined at
// the rest-to-rest ends, and yaw is irrelevant to the position metrics). After the end, the
// final position with zero derivatives.
Se3Reference reference_at(const Trajectory& reference, double t);

}  // namespace mpb

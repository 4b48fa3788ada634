#pragma once
// Flies a reference trajectory as the paper's stack does (kr_mav_control's
// quadrotor_simulator_so3 with its SO(3) controller) and measures how well and at what energy
// it tracks: the paper's tracking error and "RPM^3" columns (section V-C). docs/simulator.md
// gives every effect's source and the metric definitions with their derivation.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/dynamics/quadrotor.hpp"
#include "mpbench/sim/reference_feed.hpp"
#include "mpbench/sim/se3_controller.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

// One revolution per minute in rad/s.
inline constexpr double kRpm = 0.10471975511965977;  // 2 pi / 60

// The body the simulator flies. The paper's vehicle is the authors' F250 (ljarin/
// kr_autonomous_flight, map_plan_launch/launch/run_in_sim.launch): 1.5 kg, J = diag(6.7e-3,
// 7.0e-3, 6.3e-3) kg m^2, arm 0.125 m, rotor moment km = 0.07 (2 prop_radius) kf with
// prop_radius 0.0762 m (Quadrotor.cpp), i.e. 0.0107 N m of yaw torque per newton.
enum class Airframe {
  f250,           // the paper's airframe; mass, gravity and max thrust from QuadrotorParams
  planner_model,  // QuadrotorParams as given (the model ALTRO plans with)
};

// `params` with the airframe's inertia, arm length and yaw torque coefficient.
QuadrotorParams airframe_params(Airframe airframe, QuadrotorParams params);

// Every effect of the simulator. The defaults are the paper's set-up; sim/sim_settings.hpp
// declares the ones an experiment spec may set (all but gains, sample_stride and seed).
struct SimOptions {
  // Rigid body (RK4) and attitude loop rate. quadrotor_simulator_base.hpp: rate/simulation 1000.
  double physics_rate_hz = 1000;
  // Position loop rate: kr_mav_control's so3_control runs on each odometry message (rate/odom
  // 100 in sim.launch) and the attitude loop holds its command in between (zero-order hold).
  // Must divide physics_rate_hz; equal to it means no hold.
  double control_rate_hz = 100;
  // First-order rotor speed lag. hummingbird_params.yaml and the authors' F250: 0.05 s.
  double motor_time_constant_s = 0.05;
  // Rotor speed range; a rotor gives QuadrotorParams::max_thrust / 4 at the maximum, so the
  // thrust constant is k = max_thrust / 4 / w_max^2 and thrust saturates there. The paper's
  // 1.5 kg / 31 N vehicle is the authors' "F250" simulator model (ljarin/kr_autonomous_flight,
  // map_plan_launch/launch/run_in_sim.launch: min_rpm 1500, max_rpm 17096, 2.63e-8 N/rpm^2).
  double min_rotor_speed_rpm = 1500;
  double max_rotor_speed_rpm = 17096;
  // Linear drag on the body-horizontal velocity, kg/s (Quadrotor.cpp; 0 in both parameter sets).
  double drag_coefficient = 0;
  // Odometry latency: the position loop reads the state of this long ago (rounded to whole
  // physics steps) against the reference of now, as kr_trackers' PolyTracker does when it
  // evaluates the trajectory at ros::Time::now() on an odometry message that took time to
  // arrive (and as a ROS simulator stepping behind the wall clock does). The paper's stack runs
  // over ROS; its latency is not published. 5 ms is calibrated: it puts the default sweep's
  // GCOPTER tracking errors at the paper's 2.0-2.1 cm (docs/simulator.md, "The default sweep");
  // 0 is a latency-free stack.
  double odometry_delay_s = 0.005;
  // Beyond the paper: odometry noise (standard deviations per axis) and wind gusts.
  double position_noise_m = 0;
  double velocity_noise_mps = 0;
  double gust_force_n = 0;            // standard deviation per world axis
  double gust_time_constant_s = 1.0;  // correlation time
  // The reference the tracker sends (reference_feed.hpp): kr_trackers' PolyTracker sends no
  // jerk, and heads along the path.
  bool jerk_feedforward = false;
  YawMode yaw = YawMode::along_path;
  // The paper's evaluation script flies each trial from a uniformly random heading (
  // evaluate_traj_exp.py: yaw = random.uniform(-pi, pi) at the start); drawn from `seed`.
  // Otherwise the vehicle starts at yaw 0.
  bool random_initial_yaw = true;
  Airframe airframe = Airframe::f250;
  ControllerStyle controller = ControllerStyle::kr_so3;
  // Gains; unset: Se3Gains::kr_mav_control(inertia) for kr_so3 (gains.yaml itself on the F250),
  // Se3Gains::lee_tuned() for lee.
  // Their style is always `controller`.
  std::optional<Se3Gains> gains;

  // Extra time at the end holding the reference's final position; counted in every metric.
  double settle_s = 0;
  // The flight counts as diverged, and stops, once ||p - p_ref|| exceeds this or the state
  // stops being finite.
  double divergence_error_m = 2.0;
  // Record every n-th physics step in SimResult::samples (the final state is always recorded);
  // 0 records only the first and final states. Metrics use every step whatever this is.
  int sample_stride = 10;
  // Seeds the initial heading, the noise and the gusts.
  uint64_t seed = 0;

  // This project's earlier, ideal simulator: 500 Hz, controller on the true state every step,
  // instant rotors from 0 to 2500 rad/s, the Lee controller fed the reference's jerk, yaw 0,
  // the planner model's airframe.
  static SimOptions ideal();

  double min_rotor_speed() const { return min_rotor_speed_rpm * kRpm; }  // rad/s
  double max_rotor_speed() const { return max_rotor_speed_rpm * kRpm; }  // rad/s
  // N s^2: rotor thrust k w^2 with w in rad/s.
  double thrust_coefficient(const QuadrotorParams& params) const {
    return params.max_thrust / 4.0 / (max_rotor_speed() * max_rotor_speed());
  }
  Se3Gains resolved_gains(const QuadrotorParams& params) const;
  // "control_rate_hz must divide physics_rate_hz (1000 / 300 = 3.33)" or nothing.
  std::optional<std::string> invalid() const;
};

struct SimSample {
  double t = 0;                                           // s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            // m, flown position
  Eigen::Vector3d v = Eigen::Vector3d::Zero();            // m/s
  Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();        // m, reference position at t
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body to world
  Eigen::Vector4d rotor_speed = Eigen::Vector4d::Zero();  // rad/s, actual speeds at t
};

struct SimResult {
  // The state at t = 0, every sample_stride-th step after it, and the final state.
  std::vector<SimSample> samples;
  // Mean and max of the true ||p - p_ref|| over the states at every physics step, t = 0 to the
  // end inclusive (the paper's "tracking error", which Table II shows in cm).
  double mean_tracking_error_m = 0;
  double max_tracking_error_m = 0;
  // int sum_i w_i^3 dt over the flight, w in rad/s: (rad/s)^3 s. The paper's "RPM^3" column
  // (Table II, x 1e10), derived in docs/simulator.md. Exact for the lagged rotor speeds.
  double rotor_speed_cubed_integral = 0;
  // The same divided by the flown time: the mean of sum_i w_i^3, (rad/s)^3.
  double mean_rotor_speed_cubed = 0;
  double flown_s = 0;  // simulated time; shorter than planned when diverged
  // Share of physics steps in which at least one rotor command was clipped to its speed range.
  double saturated_fraction = 0;
  bool diverged = false;  // NaN or tracking error above divergence_error_m (or invalid options)
  std::string reason;     // why it diverged, empty otherwise
};

// Flies the airframe of options.airframe with params' mass, gravity and max thrust.
// Starts at the reference's initial state (position, velocity, and the attitude and body rate
// the controller wants there; at rest that is level hover) with the rotors at their commanded
// speeds. Each physics step: on every (physics / control)-th step the position loop reads the
// odometry (with noise, if any) and the reference; the attitude loop turns the held command
// into rotor speed commands (inverse mixer, clipped to the rotor speed range); the rotors
// lag toward them; RK4 integrates the body with the rotor thrusts k w^2 at each stage, the gust
// force and the drag. Deterministic for a seed; allocates only the sample vector (and, with an
// odometry delay, the delay's states).
SimResult simulate(const Trajectory& reference, const QuadrotorParams& params,
                   const SimOptions& options = {});

}  // namespace mpb

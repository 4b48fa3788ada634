#pragma once
// Rigid-body quadrotor shared by the ALTRO back-end and the simulator.
//
// State: position p (world, m), attitude q (unit quaternion, body to world), velocity v (world,
// m/s), body rate w (body, rad/s). Input: the four rotor thrusts f_i (N). World z points up.
// Rotors sit in a '+' layout at distance `arm_length` on the body axes: rotor 0 on +x, 1 on +y,
// 2 on -x, 3 on -y; rotors 0 and 2 spin counter-clockwise seen from above, 1 and 3 clockwise,
// so the yaw torque is c * (-f0 + f1 - f2 + f3) with c = torque_coefficient.
//   p' = v,  q' = q * (0, w) / 2,  v' = R(q) (0, 0, sum f) / m - g e3,  J w' = tau - w x J w
// The rotors' speeds (thrust = k omega^2) and their limits are the simulator's (sim/simulator.hpp).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/core/robot.hpp"

namespace mpb {

struct QuadrotorParams {
  double mass = 1.5;      // kg (paper)
  double gravity = 9.81;  // m/s^2
  Eigen::Vector3d inertia{0.0213, 0.0213,
                          0.0382};    // kg m^2, principal moments of a 250-class frame
  double arm_length = 0.17;           // m, rotor centre to body centre
  double torque_coefficient = 0.016;  // m, yaw torque per newton of rotor thrust
  double max_thrust = 31.0;           // N in total: 7.75 N per rotor (paper)
  double rotor_max_thrust() const { return max_thrust / 4.0; }
  double hover_thrust() const { return mass * gravity / 4.0; }  // per rotor

  static QuadrotorParams from_limits(const RobotLimits& limits);
};

struct QuadrotorState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
};

// Time derivative of the state, written as a state (q holds q' = q * (0, w) / 2, not unit).
struct QuadrotorStateDot {
  Eigen::Vector3d p_dot, v_dot, w_dot;
  Eigen::Vector4d q_dot;  // (w, x, y, z)
};

// Collective thrust and body torques from rotor thrusts.
Eigen::Vector4d rotor_wrench(const QuadrotorParams& params, const Eigen::Vector4d& thrusts);
// Rotor thrusts from collective thrust and body torques (inverse of rotor_wrench).
Eigen::Vector4d rotor_thrusts(const QuadrotorParams& params, const Eigen::Vector4d& wrench);

QuadrotorStateDot quadrotor_dynamics(const QuadrotorParams& params, const QuadrotorState& x,
                                     const Eigen::Vector4d& thrusts);

// One classical Runge-Kutta step of length dt, inputs held constant; renormalises q.
QuadrotorState rk4_step(const QuadrotorParams& params, const QuadrotorState& x,
                        const Eigen::Vector4d& thrusts, double dt);

// Loads on the body besides the rotors (the simulator's disturbances; ALTRO never uses them).
// kr_mav_control's Quadrotor.cpp models the same two: an external force and a linear drag on
// the body-horizontal velocity, v' -= (c / m) R P R^T v with P = diag(1, 1, 0).
struct ExternalLoads {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, world frame
  double drag_coefficient = 0;                      // kg/s
};

// Rotor thrusts at the start, the middle and the end of a step: the rotors of the simulator lag
// their command, so the thrust changes within a step and RK4 evaluates it at each stage's time.
struct StepThrusts {
  Eigen::Vector4d start, middle, end;  // N
};

QuadrotorStateDot quadrotor_dynamics(const QuadrotorParams& params, const QuadrotorState& x,
                                     const Eigen::Vector4d& thrusts, const ExternalLoads& loads);

// RK4 with the stage thrusts of `thrusts` and constant loads; with start = middle = end and no
// loads it equals the step above.
QuadrotorState rk4_step(const QuadrotorParams& params, const QuadrotorState& x,
                        const StepThrusts& thrusts, const ExternalLoads& loads, double dt);

}  // namespace mpb

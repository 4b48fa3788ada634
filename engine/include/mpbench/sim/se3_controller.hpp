#pragma once
// Geometric tracking controller on SO(3) x R^3 (T. Lee, M. Leok, N. H. McClamroch, "Geometric
// Tracking Control of a Quadrotor UAV on SE(3)", CDC 2010), in the two stages in which the
// paper's stack runs it (kr_mav_control): a position loop (so3_control, on every odometry
// message) turns position and velocity errors into a world force, a desired attitude and a
// desired body rate; an attitude loop (inside quadrotor_simulator_so3, at the physics rate, on
// the true state) turns the held command into collective thrust and body torques. World z is
// up, thrust acts along +b3. docs/simulator.md has the derivations and the differences.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

// How closely the two stages follow kr_mav_control.
enum class ControllerStyle {
  // kr_mav_control SO3Control + quadrotor_simulator_so3: the desired body rate feeds forward
  // d/dt F = m (-k_x e_v + j_d) (the k_v term is dropped), and the torque has no
  // -J (w^ R^T R_d w_d) term.
  kr_so3,
  // The exact controller of Lee et al.: d/dt F also has -k_v (a - a_d) with a the acceleration
  // the commanded thrust gives at the current attitude, and the torque keeps the
  // -J (w^ R^T R_d w_d) term. This project's earlier simulator used it.
  lee,
};

// Gains. Position gains are per unit mass as in kr_mav_control (acceleration per metre of
// error): F = m (-k_x e_p - k_v e_v + a_d + g e3).
struct Se3Gains {
  Eigen::Vector3d k_position{7.4, 7.4, 10.4};  // 1/s^2 (kr_mav_launch/config/gains.yaml)
  Eigen::Vector3d k_velocity{4.8, 4.8, 6.0};   // 1/s
  // N m/rad and N m s/rad; the defaults are gains.yaml's. Use kr_mav_control() for a vehicle.
  Eigen::Vector3d k_attitude{1.5, 1.5, 1.0};
  Eigen::Vector3d k_rate{0.13, 0.13, 0.1};
  ControllerStyle style = ControllerStyle::kr_so3;

  // The paper's simulator flew gains.yaml unchanged on the authors' F250 (run_in_sim.launch
  // loads kr_mav_launch's example_control.launch, which reads config/gains.yaml, and passes only
  // the mass), J = diag(6.7e-3, 7.0e-3, 6.3e-3) kg m^2. The attitude loop J w' = -k_R e_R -
  // k_w e_w is a second-order system per axis with w_n = sqrt(k_R / J) and zeta = k_w /
  // (2 sqrt(k_R J)); scaling both gains by J / J_F250 per axis gives a vehicle of inertia J the
  // paper's attitude dynamics: w_n 15.0 / 14.6 / 12.6 rad/s, zeta 0.65 / 0.64 / 0.63 (roll /
  // pitch / yaw). Position gains are per unit mass and need no scaling.
  static Se3Gains kr_mav_control(const Eigen::Vector3d& inertia);
  // This project's earlier gains for the default vehicle (position w = 4 rad/s, zeta = 1;
  // roll/pitch w = 25 rad/s, zeta = 0.9; yaw w = 8 rad/s, zeta = 1), with style lee.
  static Se3Gains lee_tuned();
};

// What the controller tracks at one instant: the flat outputs and their derivatives.
struct Se3Reference {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d j = Eigen::Vector3d::Zero();  // m/s^3
  double yaw = 0;                               // rad, heading of body x about world z
  double yaw_rate = 0;                          // rad/s
};

struct DesiredAttitude {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // body to world
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  // body rate of R, rad/s
};

// R_d = [b1 b2 b3] with b3 along `force`, b1 the projection of the yaw heading onto the plane
// normal to b3; omega = vee(R_d^T dR_d/dt) from the force's time derivative and the yaw rate.
// `force` must be non-zero and not parallel to the yaw heading (never the case in flight: the
// force points roughly up, the heading is horizontal).
DesiredAttitude desired_attitude(const Eigen::Vector3d& force, const Eigen::Vector3d& force_dot,
                                 double yaw, double yaw_rate);

// The position loop's output, held by the attitude loop until the next update (kr_mav_msgs
// SO3Command: force, orientation, angular_velocity).
struct AttitudeCommand {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, world frame
  DesiredAttitude desired;
};

struct Se3Command {
  double thrust = 0;                                 // N, collective
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N m, body frame
  DesiredAttitude desired;
  Eigen::Vector4d wrench() const { return {thrust, torque.x(), torque.y(), torque.z()}; }
};

class Se3Controller {
 public:
  explicit Se3Controller(const QuadrotorParams& params, const Se3Gains& gains = {})
      : params_(params), gains_(gains) {}

  // F = m (-k_x e_p - k_v e_v + a_d + g e3) from the (estimated) state, R_d and w_d from F and
  // its derivative (see ControllerStyle). Stateless and allocation-free.
  AttitudeCommand position_loop(const QuadrotorState& estimate, const Se3Reference& ref) const;

  // thrust = F . R e3 at the current attitude, and
  //   M = -k_R e_R - k_w e_w + w x J w [- J (w^ R^T R_d w_d) with style lee],
  // e_R = vee(R_d^T R - R^T R_d) / 2, e_w = w - R^T R_d w_d.
  Se3Command attitude_loop(const QuadrotorState& x, const AttitudeCommand& command) const;

  // Both stages on the same state.
  Se3Command compute(const QuadrotorState& x, const Se3Reference& ref) const {
    return attitude_loop(x, position_loop(x, ref));
  }

  const QuadrotorParams& params() const { return params_; }
  const Se3Gains& gains() const { return gains_; }

 private:
  QuadrotorParams params_;
  Se3Gains gains_;
};

}  // namespace mpb

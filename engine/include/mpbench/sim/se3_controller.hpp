#pragma once
// Geometric tracking controller on SE(3) (T. Lee, M. Leok, N. H. McClamroch, "Geometric
// Tracking Control of a Quadrotor UAV on SE(3)", CDC 2010), written for this project's frame:
// world z up, thrust along +b3 (Lee et al. use z down). The controller turns position and
// velocity errors into a desired force, takes the desired attitude from the force direction and
// a yaw reference, and turns attitude and body-rate errors into torques. The reference's
// acceleration feeds the force forward and its jerk gives the desired body rate.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

// Gains tuned for the QuadrotorParams defaults (1.5 kg, J = diag(0.0213, 0.0213, 0.0382)).
// Each loop is a second-order system; the comments give its natural frequency and damping,
// so that the gains can be rescaled for another vehicle (k_p = m w^2, k_d = 2 zeta w m, and
// the same with J per axis for the attitude loop).
struct Se3Gains {
  // Position loop: w = 4 rad/s, zeta = 1 with m = 1.5 kg. Feed-forward carries the reference,
  // so this loop only rejects the attitude loop's lag and the initial error.
  double k_position = 24.0;  // N/m
  double k_velocity = 12.0;  // N s/m
  // Attitude loop: roll/pitch w = 25 rad/s, zeta = 0.9; yaw w = 8 rad/s, zeta = 1 (its torque
  // comes from rotor drag only, c * 2 * max rotor thrust ~ 0.25 N m, so it is kept gentle).
  Eigen::Vector3d k_attitude{13.3, 13.3, 2.45};  // N m / rad
  Eigen::Vector3d k_rate{0.96, 0.96, 0.61};      // N m s / rad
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

  // The commanded wrench for state x. Stateless and allocation-free.
  //   F = -k_x e_p - k_v e_v + m (a_d + g e3),  thrust = F . R e3,
  //   M = -k_R e_R - k_w e_w + w x J w - J (w^ R^T R_d w_d),
  // with e_R = vee(R_d^T R - R^T R_d) / 2 and e_w = w - R^T R_d w_d. The desired body rate w_d
  // comes from dF/dt = -k_x e_v - k_v (a - a_d) + m j_d, where a is the acceleration the
  // commanded thrust gives at the current attitude, so w_d is exact along the flown path. The
  // desired angular acceleration (which needs the reference's snap) is taken as zero.
  Se3Command compute(const QuadrotorState& x, const Se3Reference& ref) const;

  const QuadrotorParams& params() const { return params_; }
  const Se3Gains& gains() const { return gains_; }

 private:
  QuadrotorParams params_;
  Se3Gains gains_;
};

}  // namespace mpb

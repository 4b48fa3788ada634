#include "mpbench/sim/se3_controller.hpp"

#include <cmath>

namespace mpb {
namespace {

Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return {S(2, 1), S(0, 2), S(1, 0)};
}

// d/dt (u / |u|) given du/dt.
Eigen::Vector3d normalized_rate(const Eigen::Vector3d& unit, double norm,
                                const Eigen::Vector3d& u_dot) {
  return (u_dot - unit * unit.dot(u_dot)) / norm;
}

}  // namespace

DesiredAttitude desired_attitude(const Eigen::Vector3d& force, const Eigen::Vector3d& force_dot,
                                 double yaw, double yaw_rate) {
  DesiredAttitude out;
  const double f_norm = force.norm();
  if (!(f_norm > 1e-9)) return out;  // no thrust wanted: attitude is arbitrary, keep level
  const Eigen::Vector3d b3 = force / f_norm;
  const Eigen::Vector3d b3_dot = normalized_rate(b3, f_norm, force_dot);

  const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d heading_dot = yaw_rate * Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0);
  const Eigen::Vector3d u = b3.cross(heading);
  const double u_norm = u.norm();
  if (!(u_norm > 1e-9)) return out;  // thrust horizontal along the heading: degenerate
  const Eigen::Vector3d u_dot = b3_dot.cross(heading) + b3.cross(heading_dot);
  const Eigen::Vector3d b2 = u / u_norm;
  const Eigen::Vector3d b2_dot = normalized_rate(b2, u_norm, u_dot);
  const Eigen::Vector3d b1 = b2.cross(b3);
  const Eigen::Vector3d b1_dot = b2_dot.cross(b3) + b2.cross(b3_dot);

  out.R.col(0) = b1;
  out.R.col(1) = b2;
  out.R.col(2) = b3;
  // R^T dR/dt is skew; read its three independent entries.
  out.omega = {b3.dot(b2_dot), b1.dot(b3_dot), b2.dot(b1_dot)};
  return out;
}

Se3Gains Se3Gains::kr_mav_control(const Eigen::Vector3d& inertia) {
  // The F250 of ljarin/kr_autonomous_flight run_in_sim.launch: Ixx 6.7e-3, Iyy 7.0e-3, Izz 6.3e-3.
  const Eigen::Vector3d f250(6.7e-3, 7.0e-3, 6.3e-3);
  Se3Gains g;
  const Eigen::Vector3d scale = inertia.cwiseQuotient(f250);
  g.k_attitude = g.k_attitude.cwiseProduct(scale);
  g.k_rate = g.k_rate.cwiseProduct(scale);
  return g;
}

Se3Gains Se3Gains::lee_tuned() {
  Se3Gains g;
  g.k_position = Eigen::Vector3d::Constant(16.0);  // 24 N/m at 1.5 kg
  g.k_velocity = Eigen::Vector3d::Constant(8.0);   // 12 N s/m at 1.5 kg
  g.k_attitude = {13.3, 13.3, 2.45};
  g.k_rate = {0.96, 0.96, 0.61};
  g.style = ControllerStyle::lee;
  return g;
}

AttitudeCommand Se3Controller::position_loop(const QuadrotorState& x,
                                             const Se3Reference& ref) const {
  const double m = params_.mass;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_p = x.p - ref.p;
  const Eigen::Vector3d e_v = x.v - ref.v;
  AttitudeCommand out;
  out.force = m * (-gains_.k_position.cwiseProduct(e_p) - gains_.k_velocity.cwiseProduct(e_v) +
                   ref.a + params_.gravity * e3);
  Eigen::Vector3d force_dot = m * (-gains_.k_position.cwiseProduct(e_v) + ref.j);
  if (gains_.style == ControllerStyle::lee) {
    // The velocity error's derivative is the acceleration error; the acceleration is what the
    // commanded thrust gives at the current attitude.
    const Eigen::Vector3d b3 = x.q * e3;
    const Eigen::Vector3d accel = out.force.dot(b3) / m * b3 - params_.gravity * e3;
    force_dot -= m * gains_.k_velocity.cwiseProduct(accel - ref.a);
  }
  out.desired = desired_attitude(out.force, force_dot, ref.yaw, ref.yaw_rate);
  return out;
}

Se3Command Se3Controller::attitude_loop(const QuadrotorState& x,
                                        const AttitudeCommand& command) const {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  Se3Command cmd;
  cmd.desired = command.desired;
  cmd.thrust = command.force.dot(R.col(2));
  const Eigen::Matrix3d& Rd = command.desired.R;
  const Eigen::Vector3d e_R = 0.5 * vee(Rd.transpose() * R - R.transpose() * Rd);
  const Eigen::Vector3d omega_ref = R.transpose() * (Rd * command.desired.omega);  // body frame
  const Eigen::Vector3d e_w = x.w - omega_ref;
  const Eigen::Vector3d& J = params_.inertia;
  cmd.torque = -gains_.k_attitude.cwiseProduct(e_R) - gains_.k_rate.cwiseProduct(e_w) +
               x.w.cross(J.cwiseProduct(x.w));
  if (gains_.style == ControllerStyle::lee) cmd.torque -= J.cwiseProduct(x.w.cross(omega_ref));
  return cmd;
}

}  // namespace mpb

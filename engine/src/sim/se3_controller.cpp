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

Se3Command Se3Controller::compute(const QuadrotorState& x, const Se3Reference& ref) const {
  const double m = params_.mass;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const Eigen::Vector3d b3 = R.col(2);

  const Eigen::Vector3d e_p = x.p - ref.p;
  const Eigen::Vector3d e_v = x.v - ref.v;
  const Eigen::Vector3d force =
      -gains_.k_position * e_p - gains_.k_velocity * e_v + m * (ref.a + params_.gravity * e3);

  Se3Command cmd;
  cmd.thrust = force.dot(b3);
  const Eigen::Vector3d accel = cmd.thrust / m * b3 - params_.gravity * e3;
  const Eigen::Vector3d force_dot =
      -gains_.k_position * e_v - gains_.k_velocity * (accel - ref.a) + m * ref.j;
  cmd.desired = desired_attitude(force, force_dot, ref.yaw, ref.yaw_rate);

  const Eigen::Matrix3d& Rd = cmd.desired.R;
  const Eigen::Vector3d e_R = 0.5 * vee(Rd.transpose() * R - R.transpose() * Rd);
  const Eigen::Vector3d omega_ref = R.transpose() * (Rd * cmd.desired.omega);  // in body frame
  const Eigen::Vector3d e_w = x.w - omega_ref;
  const Eigen::Vector3d& J = params_.inertia;
  cmd.torque = -gains_.k_attitude.cwiseProduct(e_R) - gains_.k_rate.cwiseProduct(e_w) +
               x.w.cross(J.cwiseProduct(x.w)) - J.cwiseProduct(x.w.cross(omega_ref));
  return cmd;
}

}  // namespace mpb

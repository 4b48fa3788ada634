#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

QuadrotorParams QuadrotorParams::from_limits(const RobotLimits& limits) {
  QuadrotorParams p;
  p.mass = limits.mass;
  p.gravity = limits.gravity;
  p.max_thrust = limits.max_thrust;
  return p;
}

Eigen::Vector4d rotor_wrench(const QuadrotorParams& params, const Eigen::Vector4d& f) {
  const double l = params.arm_length, c = params.torque_coefficient;
  return {f.sum(), l * (f[1] - f[3]), l * (f[2] - f[0]), c * (-f[0] + f[1] - f[2] + f[3])};
}

Eigen::Vector4d rotor_thrusts(const QuadrotorParams& params, const Eigen::Vector4d& u) {
  // Inverse of the mixer above: T = sum f, tx = l (f1 - f3), ty = l (f2 - f0),
  // tz = c (f1 + f3 - f0 - f2).
  const double l = params.arm_length, c = params.torque_coefficient;
  const double T = u[0], tx = u[1], ty = u[2], tz = u[3];
  const double even = 0.5 * (T - tz / c);  // f0 + f2
  const double odd = 0.5 * (T + tz / c);   // f1 + f3
  return {0.5 * (even - ty / l), 0.5 * (odd + tx / l), 0.5 * (even + ty / l), 0.5 * (odd - tx / l)};
}

QuadrotorStateDot quadrotor_dynamics(const QuadrotorParams& params, const QuadrotorState& x,
                                     const Eigen::Vector4d& thrusts, const ExternalLoads& loads) {
  QuadrotorStateDot d = quadrotor_dynamics(params, x, thrusts);
  d.v_dot += loads.force / params.mass;
  if (loads.drag_coefficient != 0) {
    // Drag opposes the velocity's body-horizontal part (no drag along the thrust axis).
    Eigen::Vector3d v_body = x.q.conjugate() * x.v;
    v_body.z() = 0;
    d.v_dot -= loads.drag_coefficient / params.mass * (x.q * v_body);
  }
  return d;
}

QuadrotorStateDot quadrotor_dynamics(const QuadrotorParams& params, const QuadrotorState& x,
                                     const Eigen::Vector4d& thrusts) {
  const Eigen::Vector4d u = rotor_wrench(params, thrusts);
  const Eigen::Vector3d J = params.inertia;
  QuadrotorStateDot d;
  d.p_dot = x.v;
  d.v_dot = x.q * Eigen::Vector3d(0, 0, u[0] / params.mass) - Eigen::Vector3d(0, 0, params.gravity);
  const Eigen::Vector3d Jw = J.cwiseProduct(x.w);
  d.w_dot = (u.tail<3>() - x.w.cross(Jw)).cwiseQuotient(J);
  const Eigen::Quaterniond qw = x.q * Eigen::Quaterniond(0, x.w.x(), x.w.y(), x.w.z());
  d.q_dot = 0.5 * Eigen::Vector4d(qw.w(), qw.x(), qw.y(), qw.z());
  return d;
}

namespace {

QuadrotorState advance(const QuadrotorState& x, const QuadrotorStateDot& d, double h) {
  QuadrotorState y;
  y.p = x.p + h * d.p_dot;
  y.v = x.v + h * d.v_dot;
  y.w = x.w + h * d.w_dot;
  y.q = Eigen::Quaterniond(x.q.w() + h * d.q_dot[0], x.q.x() + h * d.q_dot[1],
                           x.q.y() + h * d.q_dot[2], x.q.z() + h * d.q_dot[3]);
  return y;
}

QuadrotorState rk4_combine(const QuadrotorState& x, const QuadrotorStateDot& k1,
                           const QuadrotorStateDot& k2, const QuadrotorStateDot& k3,
                           const QuadrotorStateDot& k4, double dt) {
  QuadrotorStateDot sum;
  sum.p_dot = (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot) / 6;
  sum.v_dot = (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot) / 6;
  sum.w_dot = (k1.w_dot + 2 * k2.w_dot + 2 * k3.w_dot + k4.w_dot) / 6;
  sum.q_dot = (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot) / 6;
  QuadrotorState y = advance(x, sum, dt);
  y.q.normalize();
  return y;
}

}  // namespace

QuadrotorState rk4_step(const QuadrotorParams& params, const QuadrotorState& x,
                        const Eigen::Vector4d& thrusts, double dt) {
  const QuadrotorStateDot k1 = quadrotor_dynamics(params, x, thrusts);
  const QuadrotorStateDot k2 = quadrotor_dynamics(params, advance(x, k1, dt / 2), thrusts);
  const QuadrotorStateDot k3 = quadrotor_dynamics(params, advance(x, k2, dt / 2), thrusts);
  const QuadrotorStateDot k4 = quadrotor_dynamics(params, advance(x, k3, dt), thrusts);
  return rk4_combine(x, k1, k2, k3, k4, dt);
}

QuadrotorState rk4_step(const QuadrotorParams& params, const QuadrotorState& x,
                        const StepThrusts& f, const ExternalLoads& loads, double dt) {
  const QuadrotorStateDot k1 = quadrotor_dynamics(params, x, f.start, loads);
  const QuadrotorStateDot k2 = quadrotor_dynamics(params, advance(x, k1, dt / 2), f.middle, loads);
  const QuadrotorStateDot k3 = quadrotor_dynamics(params, advance(x, k2, dt / 2), f.middle, loads);
  const QuadrotorStateDot k4 = quadrotor_dynamics(params, advance(x, k3, dt), f.end, loads);
  return rk4_combine(x, k1, k2, k3, k4, dt);
}

}  // namespace mpb

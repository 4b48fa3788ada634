#include "mpbench/backend/altro_dynamics.hpp"

#include "mpbench/dynamics/attitude.hpp"

namespace mpb {
namespace {

// The rigid body as 13 numbers (p, q as w x y z, v, w) and its sensitivity to (dx, du): the 16
// error-state columns (body 12, thrusts 4), then the 4 thrust-rate columns.
using Vec13 = Eigen::Matrix<double, 13, 1>;
constexpr int kSensCols = kAltroErrorDim + kAltroInputDim;
using Sens = Eigen::Matrix<double, 13, kSensCols>;
constexpr int kThrustCol = kAltroBodyErrorDim;
constexpr int kRateCol = kAltroErrorDim;

Vec13 pack(const QuadrotorState& x) {
  Vec13 s;
  s << x.p, x.q.w(), x.q.x(), x.q.y(), x.q.z(), x.v, x.w;
  return s;
}

// Intermediate RK4 stages carry non-unit quaternions; Eigen's constructor keeps them as given.
QuadrotorState unpack(const Vec13& s) {
  QuadrotorState x;
  x.p = s.segment<3>(0);
  x.q = Eigen::Quaterniond(s[3], s[4], s[5], s[6]);
  x.v = s.segment<3>(7);
  x.w = s.segment<3>(10);
  return x;
}

// The shared rigid-body model (quadrotor.cpp) on a packed state.
Vec13 derivative(const QuadrotorParams& P, const Vec13& X, const Eigen::Vector4d& f) {
  const QuadrotorStateDot d = quadrotor_dynamics(P, unpack(X), f);
  Vec13 k;
  k << d.p_dot, d.q_dot, d.v_dot, d.w_dot;
  return k;
}

// Sensitivity of one RK4 stage's derivative: dk = Fx S + Fu dF, where the stage's thrust is
// F = f_k + ramp u_k (ramp = the stage's time into the interval), so dF/d(df) = I and
// dF/du = ramp I. Rotation is Eigen's
// q * v = v + 2 s (u x v) + 2 u x (u x v), valid for the non-unit quaternions of the stages, so it
// is differentiated as that polynomial rather than as a rotation matrix.
void stage_sensitivity(const QuadrotorParams& P, const Eigen::Matrix4d& mixer, const Vec13& X,
                       const Eigen::Vector4d& f, double ramp, const Sens& S, Sens& dk) {
  const Eigen::Vector3d w = X.segment<3>(10);
  const Eigen::Vector4d q = X.segment<4>(3);
  const double s = q[0];
  const Eigen::Vector3d u = q.tail<3>();
  const Eigen::Vector3d J = P.inertia;
  const Eigen::Vector3d c(0, 0, mixer.row(0).dot(f) / P.mass);
  const Eigen::Vector3d uc = u.cross(c);
  const Eigen::Vector3d Jw = J.cwiseProduct(w);
  const Eigen::Vector4d qw(0, w.x(), w.y(), w.z());

  Eigen::Matrix<double, 3, 4> dv_dq;
  dv_dq.col(0) = 2 * uc;
  dv_dq.rightCols<3>() = -2 * s * skew(c) + 2 * (u.dot(c) * Eigen::Matrix3d::Identity() +
                                                 u * c.transpose() - 2 * c * u.transpose());
  const Eigen::Matrix<double, 4, 3> dq_dw = 0.5 * attitude_jacobian(q);  // 0.5 L(q) H
  const Eigen::Matrix4d dq_dq = 0.5 * quat_right(qw);
  const Eigen::Matrix3d dw_dw =
      J.cwiseInverse().asDiagonal() * (skew(Jw) - skew(w) * J.asDiagonal().toDenseMatrix());

  dk.middleRows<3>(0) = S.middleRows<3>(7);
  dk.middleRows<4>(3) = dq_dq * S.middleRows<4>(3) + dq_dw * S.middleRows<3>(10);
  dk.middleRows<3>(7) = dv_dq * S.middleRows<4>(3);
  dk.middleRows<3>(10) = dw_dw * S.middleRows<3>(10);
  // Thrusts: collective thrust along the (unnormalised) body z, torques through the mixer.
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d rz = (e3 + 2 * s * u.cross(e3) + 2 * u.cross(u.cross(e3))) / P.mass;
  Eigen::Matrix<double, 13, 4> Fu = Eigen::Matrix<double, 13, 4>::Zero();
  Fu.middleRows<3>(7) = rz * mixer.row(0);
  Fu.middleRows<3>(10) = J.cwiseInverse().asDiagonal() * mixer.bottomRows<3>();
  dk.middleCols<4>(kThrustCol) += Fu;
  dk.middleCols<4>(kRateCol) += ramp * Fu;
}

}  // namespace

AltroError state_error(const AltroState& x, const AltroState& x_ref) {
  AltroError e;
  e << x.body.p - x_ref.body.p, attitude_error(x.body.q, x_ref.body.q), x.body.v - x_ref.body.v,
      x.body.w - x_ref.body.w, x.thrust - x_ref.thrust;
  return e;
}

AltroState state_retract(const AltroState& x_ref, const AltroError& dx) {
  AltroState x;
  x.body.p = x_ref.body.p + dx.segment<3>(0);
  x.body.q = attitude_retract(x_ref.body.q, dx.segment<3>(3));
  x.body.v = x_ref.body.v + dx.segment<3>(6);
  x.body.w = x_ref.body.w + dx.segment<3>(9);
  x.thrust = x_ref.thrust + dx.segment<4>(12);
  return x;
}

AltroState AltroDynamics::step(const AltroState& x, const Eigen::Vector4d& rate) const {
  const double h = dt_ / substeps_;
  Vec13 X = pack(x.body);
  for (int i = 0; i < substeps_; ++i) {
    const Eigen::Vector4d f = x.thrust + (i * h) * rate;  // the ramp at this substep's start
    const Vec13 k1 = derivative(params_, X, f);
    const Vec13 k2 = derivative(params_, X + 0.5 * h * k1, f + 0.5 * h * rate);
    const Vec13 k3 = derivative(params_, X + 0.5 * h * k2, f + 0.5 * h * rate);
    const Vec13 k4 = derivative(params_, X + h * k3, f + h * rate);
    X += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    X.segment<4>(3).normalize();
  }
  AltroState y;
  y.body = unpack(X);
  y.thrust = x.thrust + dt_ * rate;
  return y;
}

void AltroDynamics::jacobians(const AltroState& x, const Eigen::Vector4d& rate, AltroStateMatrix& A,
                              AltroInputMatrix& B) const {
  // Mixer as a matrix: wrench = M f (rotor_wrench is linear in f).
  Eigen::Matrix4d mixer;
  for (int i = 0; i < 4; ++i) mixer.col(i) = rotor_wrench(params_, Eigen::Vector4d::Unit(i));

  // Seed: d(packed body)/d(dx, du) = [E(x) 0 0], E = blockdiag(I, G(q), I, I); then the chain
  // rule through every RK4 stage of every substep.
  Vec13 X = pack(x.body);
  Sens D = Sens::Zero();
  D.block<3, 3>(0, 0).setIdentity();
  D.block<4, 3>(3, 3) = attitude_jacobian(X.segment<4>(3));
  D.block<3, 3>(7, 6).setIdentity();
  D.block<3, 3>(10, 9).setIdentity();
  const double h = dt_ / substeps_;
  Sens d1, d2, d3, d4;
  for (int i = 0; i < substeps_; ++i) {
    const double t0 = i * h;  // time into the interval: the stage thrust is f + t u
    const Eigen::Vector4d f = x.thrust + t0 * rate;
    const Eigen::Vector4d f_mid = f + 0.5 * h * rate, f_end = f + h * rate;
    const Vec13 k1 = derivative(params_, X, f);
    const Vec13 k2 = derivative(params_, X + 0.5 * h * k1, f_mid);
    const Vec13 k3 = derivative(params_, X + 0.5 * h * k2, f_mid);
    const Vec13 k4 = derivative(params_, X + h * k3, f_end);
    stage_sensitivity(params_, mixer, X, f, t0, D, d1);
    stage_sensitivity(params_, mixer, X + 0.5 * h * k1, f_mid, t0 + 0.5 * h, D + 0.5 * h * d1, d2);
    stage_sensitivity(params_, mixer, X + 0.5 * h * k2, f_mid, t0 + 0.5 * h, D + 0.5 * h * d2, d3);
    stage_sensitivity(params_, mixer, X + h * k3, f_end, t0 + h, D + h * d3, d4);
    X += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    D += h / 6 * (d1 + 2 * d2 + 2 * d3 + d4);
    // Each substep normalises q: d normalise(q)/dq = (I - qn qn^T) / |q|.
    const double n = X.segment<4>(3).norm();
    X.segment<4>(3) /= n;
    const Eigen::Vector4d qn = X.segment<4>(3);
    D.middleRows<4>(3) =
        ((Eigen::Matrix4d::Identity() - qn * qn.transpose()) / n) * D.middleRows<4>(3).eval();
  }

  // Into the error state at the next knot: the attitude rows through G(q)^T.
  const Eigen::Matrix<double, 3, 4> Gt = attitude_jacobian(X.segment<4>(3)).transpose();
  Eigen::Matrix<double, kAltroErrorDim, kSensCols> E =
      Eigen::Matrix<double, kAltroErrorDim, kSensCols>::Zero();
  E.middleRows<3>(0) = D.middleRows<3>(0);
  E.middleRows<3>(3) = Gt * D.middleRows<4>(3);
  E.middleRows<3>(6) = D.middleRows<3>(7);
  E.middleRows<3>(9) = D.middleRows<3>(10);
  // Thrusts: f_next = f + dt u.
  E.block<4, 4>(kThrustCol, kThrustCol).setIdentity();
  E.block<4, 4>(kThrustCol, kRateCol) = dt_ * Eigen::Matrix4d::Identity();
  A = E.leftCols<kAltroErrorDim>();
  B = E.rightCols<kAltroInputDim>();
}

Eigen::Vector3d AltroDynamics::acceleration(const AltroState& x) const {
  return x.body.q * Eigen::Vector3d(0, 0, x.thrust.sum() / params_.mass) -
         Eigen::Vector3d(0, 0, params_.gravity);
}

Eigen::Vector3d AltroDynamics::jerk(const AltroState& x, const Eigen::Vector4d& rate) const {
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  return x.body.q * (x.body.w.cross(e3) * x.thrust.sum() + e3 * rate.sum()) / params_.mass;
}

}  // namespace mpb

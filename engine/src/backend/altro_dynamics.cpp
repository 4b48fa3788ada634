#include "mpbench/backend/altro_dynamics.hpp"

#include "mpbench/dynamics/attitude.hpp"

namespace mpb {
namespace {

// The full state as 13 numbers (p, q as w x y z, v, w) and its sensitivity to (dx, du): 13 x 16.
using Vec13 = Eigen::Matrix<double, 13, 1>;
using Sens = Eigen::Matrix<double, 13, kAltroErrorDim + kAltroInputDim>;

Vec13 pack(const QuadrotorState& x) {
  Vec13 s;
  s << x.p, x.q.w(), x.q.x(), x.q.y(), x.q.z(), x.v, x.w;
  return s;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// The continuous dynamics of quadrotor.cpp on a packed state, and its Jacobian applied to the
// sensitivity S (dk = Fx S + [0 Fu]). The intermediate RK4 stages carry non-unit quaternions,
// and rotation is Eigen's q * v = v + 2 s (u x v) + 2 u x (u x v), so it is differentiated as
// that polynomial rather than as a rotation matrix.
void stage(const QuadrotorParams& P, const Eigen::Matrix<double, 4, 4>& mixer, const Vec13& X,
           const Eigen::Vector4d& f, const Sens& S, Vec13& k, Sens& dk) {
  const Eigen::Vector3d v = X.segment<3>(7), w = X.segment<3>(10);
  const Eigen::Vector4d q = X.segment<4>(3);
  const double s = q[0];
  const Eigen::Vector3d u = q.tail<3>();
  const Eigen::Vector3d J = P.inertia;
  const Eigen::Vector4d wrench = mixer * f;
  const Eigen::Vector3d c(0, 0, wrench[0] / P.mass);

  const Eigen::Vector3d uc = u.cross(c);
  const Eigen::Vector3d rc = c + 2 * s * uc + 2 * u.cross(uc);
  const Eigen::Vector3d Jw = J.cwiseProduct(w);
  const Eigen::Vector4d qw(0, w.x(), w.y(), w.z());
  k.segment<3>(0) = v;
  k.segment<4>(3) = 0.5 * quat_left(q) * qw;
  k.segment<3>(7) = rc - Eigen::Vector3d(0, 0, P.gravity);
  k.segment<3>(10) = (wrench.tail<3>() - w.cross(Jw)).cwiseQuotient(J);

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
  // Inputs: collective thrust along the (unnormalised) body z, torques through the mixer.
  const Eigen::Vector3d rz = (Eigen::Vector3d::UnitZ() + 2 * s * u.cross(Eigen::Vector3d::UnitZ()) +
                              2 * u.cross(u.cross(Eigen::Vector3d::UnitZ()))) /
                             P.mass;
  dk.block<3, 4>(7, kAltroErrorDim) += rz * mixer.row(0);
  dk.block<3, 4>(10, kAltroErrorDim) += J.cwiseInverse().asDiagonal() * mixer.bottomRows<3>();
}

}  // namespace

AltroError state_error(const QuadrotorState& x, const QuadrotorState& x_ref) {
  AltroError e;
  e << x.p - x_ref.p, attitude_error(x.q, x_ref.q), x.v - x_ref.v, x.w - x_ref.w;
  return e;
}

QuadrotorState state_retract(const QuadrotorState& x_ref, const AltroError& dx) {
  QuadrotorState x;
  x.p = x_ref.p + dx.segment<3>(0);
  x.q = attitude_retract(x_ref.q, dx.segment<3>(3));
  x.v = x_ref.v + dx.segment<3>(6);
  x.w = x_ref.w + dx.segment<3>(9);
  return x;
}

void AltroDynamics::jacobians(const QuadrotorState& x, const Eigen::Vector4d& f,
                              AltroStateMatrix& A, AltroInputMatrix& B) const {
  // Mixer as a matrix: wrench = M f (rotor_wrench is linear in f).
  Eigen::Matrix4d mixer;
  for (int i = 0; i < 4; ++i) mixer.col(i) = rotor_wrench(params_, Eigen::Vector4d::Unit(i));

  // Seed: d(packed x)/d(dx, du) = [E(x) 0], E = blockdiag(I, G(q), I, I).
  const Vec13 x0 = pack(x);
  Sens seed = Sens::Zero();
  seed.block<3, 3>(0, 0).setIdentity();
  seed.block<4, 3>(3, 3) = attitude_jacobian(x0.segment<4>(3));
  seed.block<3, 3>(7, 6).setIdentity();
  seed.block<3, 3>(10, 9).setIdentity();

  const double h = dt_;
  Vec13 k1, k2, k3, k4;
  Sens d1, d2, d3, d4;
  stage(params_, mixer, x0, f, seed, k1, d1);
  stage(params_, mixer, x0 + 0.5 * h * k1, f, seed + 0.5 * h * d1, k2, d2);
  stage(params_, mixer, x0 + 0.5 * h * k2, f, seed + 0.5 * h * d2, k3, d3);
  stage(params_, mixer, x0 + h * k3, f, seed + h * d3, k4, d4);
  const Vec13 x1 = x0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  const Sens D = seed + h / 6 * (d1 + 2 * d2 + 2 * d3 + d4);

  // rk4_step normalises q; d normalise(q)/dq = (I - qn qn^T) / |q|, and G(qn)^T qn = 0, so the
  // attitude rows of the error-state Jacobian are G(qn)^T D_q / |q|.
  const Eigen::Vector4d q1 = x1.segment<4>(3);
  const double n = q1.norm();
  const Eigen::Matrix<double, 3, 4> Gt = attitude_jacobian(q1 / n).transpose() / n;
  Eigen::Matrix<double, kAltroErrorDim, kAltroErrorDim + kAltroInputDim> E;
  E.middleRows<3>(0) = D.middleRows<3>(0);
  E.middleRows<3>(3) = Gt * D.middleRows<4>(3);
  E.middleRows<3>(6) = D.middleRows<3>(7);
  E.middleRows<3>(9) = D.middleRows<3>(10);
  A = E.leftCols<kAltroErrorDim>();
  B = E.rightCols<kAltroInputDim>();
}

}  // namespace mpb

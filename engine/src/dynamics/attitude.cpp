#include "mpbench/dynamics/attitude.hpp"

#include <cmath>

namespace mpb {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

Eigen::Vector4d quat_to_vector(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Quaterniond quat_from_vector(const Eigen::Vector4d& v) {
  return Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
}

Eigen::Matrix4d quat_left(const Eigen::Vector4d& q) {
  Eigen::Matrix4d L;
  L(0, 0) = q[0];
  L.block<1, 3>(0, 1) = -q.tail<3>().transpose();
  L.block<3, 1>(1, 0) = q.tail<3>();
  L.block<3, 3>(1, 1) = q[0] * Eigen::Matrix3d::Identity() + skew(q.tail<3>());
  return L;
}

Eigen::Matrix4d quat_right(const Eigen::Vector4d& q) {
  Eigen::Matrix4d R;
  R(0, 0) = q[0];
  R.block<1, 3>(0, 1) = -q.tail<3>().transpose();
  R.block<3, 1>(1, 0) = q.tail<3>();
  R.block<3, 3>(1, 1) = q[0] * Eigen::Matrix3d::Identity() - skew(q.tail<3>());
  return R;
}

AttitudeJacobian attitude_jacobian(const Eigen::Vector4d& q) {
  return quat_left(q).rightCols<3>();  // L(q) H picks the last three columns
}

Eigen::Quaterniond cayley_map(const Eigen::Vector3d& phi) {
  const double scale = 1.0 / std::sqrt(1.0 + phi.squaredNorm());
  return Eigen::Quaterniond(scale, scale * phi.x(), scale * phi.y(), scale * phi.z());
}

Eigen::Vector3d rodrigues(const Eigen::Quaterniond& q) {
  // At s = 0 the error is a half turn, where the parameters are unbounded; clamp instead of
  // returning inf so a line search sees a huge but finite error.
  double s = q.w();
  if (std::abs(s) < 1e-12) s = s < 0 ? -1e-12 : 1e-12;
  return q.vec() / s;
}

Eigen::Quaterniond attitude_retract(const Eigen::Quaterniond& q, const Eigen::Vector3d& phi) {
  return q * cayley_map(phi);
}

Eigen::Vector3d attitude_error(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_ref) {
  return rodrigues(q_ref.conjugate() * q);
}

}  // namespace mpb

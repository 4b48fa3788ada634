#pragma once
// Quaternion algebra for optimising over attitudes (Jackson, Tracy, Manchester, "Planning with
// attitude", IEEE RA-L 2021). A unit quaternion has 4 numbers but 3 degrees of freedom, so the
// solvers work on a 3-parameter error: Rodrigues (Gibbs) parameters phi = v / s of the relative
// quaternion, whose inverse is the Cayley map. Quaternions are (w, x, y, z) as in quadrotor.hpp.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mpb {

using AttitudeJacobian = Eigen::Matrix<double, 4, 3>;

// The cross-product matrix: skew(a) b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

Eigen::Vector4d quat_to_vector(const Eigen::Quaterniond& q);  // (w, x, y, z)
Eigen::Quaterniond quat_from_vector(const Eigen::Vector4d& v);

// q * p = quat_left(q) p and p * q = quat_right(q) p, quaternions as (w, x, y, z) vectors.
Eigen::Matrix4d quat_left(const Eigen::Vector4d& q);
Eigen::Matrix4d quat_right(const Eigen::Vector4d& q);

// G(q) = L(q) H with H = [0; I3]: d/dphi of q * cayley(phi) at phi = 0. For unit q, G(q)^T is
// the derivative of rodrigues(q_ref^* * q) with respect to q at q = q_ref.
AttitudeJacobian attitude_jacobian(const Eigen::Vector4d& q);

// phi -> (1, phi) / sqrt(1 + |phi|^2), and its inverse v / s (defined away from s = 0; the sign
// of q does not matter).
Eigen::Quaterniond cayley_map(const Eigen::Vector3d& phi);
Eigen::Vector3d rodrigues(const Eigen::Quaterniond& q);

// q (+) phi = q * cayley(phi), and q (-) q_ref = rodrigues(q_ref^* * q): inverse of each other.
Eigen::Quaterniond attitude_retract(const Eigen::Quaterniond& q, const Eigen::Vector3d& phi);
Eigen::Vector3d attitude_error(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_ref);

}  // namespace mpb

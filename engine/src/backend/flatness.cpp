#include "mpbench/backend/flatness.hpp"

namespace mpb {

Eigen::Vector3d FlatThrust::thrust_gradient(const Eigen::Vector3d& a) const {
  const Eigen::Vector3d z = lifted(a);
  const double n = z.norm();
  return n > 1e-12 ? Eigen::Vector3d(mass_ * z / n) : Eigen::Vector3d::Zero();
}

}  // namespace mpb

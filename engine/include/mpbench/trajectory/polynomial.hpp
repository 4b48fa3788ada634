#pragma once
// One polynomial piece of a Trajectory (trajectory.hpp): its order-th derivative at s, the time
// since the piece began, by Horner's rule on sum_k k!/(k-order)! c_k s^(k-order).
#include <Eigen/Core>

namespace mpb {

inline Eigen::Vector3d polynomial_derivative(const Eigen::Matrix<double, 3, Eigen::Dynamic>& c,
                                             double s, int order) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = static_cast<int>(c.cols()) - 1; k >= order; --k) {
    double factor = 1;
    for (int m = 0; m < order; ++m) factor *= (k - m);
    out = out * s + factor * c.col(k);
  }
  return out;
}

}  // namespace mpb

#pragma once
// A convex polytope in H-representation {x : A x <= b}; rows of A are outward normals.
#include <Eigen/Core>

namespace mpb {

struct Polytope {
  Eigen::MatrixX3d A;
  Eigen::VectorXd b;

  int faces() const { return static_cast<int>(b.size()); }
  bool contains(const Eigen::Vector3d& p, double tolerance = 1e-9) const {
    return ((A * p - b).array() <= tolerance).all();
  }
  // Largest violation max_i (a_i . p - b_i), <= 0 inside.
  double violation(const Eigen::Vector3d& p) const { return (A * p - b).maxCoeff(); }
};

}  // namespace mpb

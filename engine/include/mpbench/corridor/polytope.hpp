#pragma once
// A convex polytope in H-representation {x : A x <= b}; rows of A are outward normals.
#include <vector>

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

// Vertices of a bounded polytope: every intersection of three face planes that satisfies all
// half-spaces (to `tolerance`), duplicates merged. O(m^4) for m faces, which is cheap for the
// 6-30 faces of a corridor polytope and needs no LP solver.
std::vector<Eigen::Vector3d> polytope_vertices(const Polytope& polytope, double tolerance = 1e-9);

// The same polytope without redundant half-spaces: a face is kept only when the vertices on
// its plane span a 2-D facet (three non-collinear vertices). The polytope must be bounded.
Polytope remove_redundant(const Polytope& polytope, double tolerance = 1e-9);

// {x : A1 x <= b1, A2 x <= b2}, rows stacked (redundant rows kept).
Polytope intersect(const Polytope& first, const Polytope& second);

}  // namespace mpb

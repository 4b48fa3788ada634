#include "mpbench/corridor/polytope.hpp"

#include <Eigen/Dense>

namespace mpb {
namespace {

// Vertices on the plane of face `k` (within tolerance), as indices into `vertices`.
bool spans_facet(const Polytope& polytope, int k, const std::vector<Eigen::Vector3d>& vertices,
                 double tolerance) {
  const Eigen::Vector3d n = polytope.A.row(k).transpose();
  const double scale = std::max(1.0, n.norm());
  std::vector<Eigen::Vector3d> on;
  for (const auto& v : vertices)
    if (std::abs(n.dot(v) - polytope.b(k)) <= 1e3 * tolerance * scale) on.push_back(v);
  if (on.size() < 3) return false;
  // Three non-collinear vertices: the largest triangle over a fixed first vertex is enough,
  // since every vertex of a planar face lies on that plane.
  for (size_t i = 1; i < on.size(); ++i)
    for (size_t j = i + 1; j < on.size(); ++j)
      if ((on[i] - on[0]).cross(on[j] - on[0]).norm() > 1e-9) return true;
  return false;
}

}  // namespace

std::vector<Eigen::Vector3d> polytope_vertices(const Polytope& polytope, double tolerance) {
  std::vector<Eigen::Vector3d> out;
  const int m = polytope.faces();
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j)
      for (int k = j + 1; k < m; ++k) {
        Eigen::Matrix3d M;
        M << polytope.A.row(i), polytope.A.row(j), polytope.A.row(k);
        const double det = M.determinant();
        if (std::abs(det) < 1e-12) continue;  // parallel planes meet in no single point
        const Eigen::Vector3d x =
            M.partialPivLu().solve(Eigen::Vector3d(polytope.b(i), polytope.b(j), polytope.b(k)));
        if (!polytope.contains(x, tolerance * std::max(1.0, x.norm()))) continue;
        bool duplicate = false;
        for (const auto& v : out)
          if ((v - x).norm() < 1e-9) duplicate = true;
        if (!duplicate) out.push_back(x);
      }
  return out;
}

Polytope remove_redundant(const Polytope& polytope, double tolerance) {
  const auto vertices = polytope_vertices(polytope, tolerance);
  std::vector<int> keep;
  for (int k = 0; k < polytope.faces(); ++k) {
    if (!spans_facet(polytope, k, vertices, tolerance)) continue;
    // Two coincident planes would both span the same facet: keep the first.
    bool duplicate = false;
    for (int j : keep)
      if ((polytope.A.row(j) - polytope.A.row(k)).norm() < 1e-12 &&
          std::abs(polytope.b(j) - polytope.b(k)) < 1e-12)
        duplicate = true;
    if (!duplicate) keep.push_back(k);
  }
  Polytope out;
  out.A.resize(static_cast<Eigen::Index>(keep.size()), 3);
  out.b.resize(static_cast<Eigen::Index>(keep.size()));
  for (size_t r = 0; r < keep.size(); ++r) {
    out.A.row(static_cast<Eigen::Index>(r)) = polytope.A.row(keep[r]);
    out.b(static_cast<Eigen::Index>(r)) = polytope.b(keep[r]);
  }
  return out;
}

Polytope intersect(const Polytope& first, const Polytope& second) {
  Polytope out;
  out.A.resize(first.faces() + second.faces(), 3);
  out.b.resize(first.faces() + second.faces());
  out.A << first.A, second.A;
  out.b << first.b, second.b;
  return out;
}

}  // namespace mpb

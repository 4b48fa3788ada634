#include "mpbench/corridor/ellipsoid_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mpb {
namespace {

// Any unit vector orthogonal to the unit vector e.
Eigen::Vector3d orthogonal(const Eigen::Vector3d& e) {
  const Eigen::Vector3d helper =
      std::abs(e.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return e.cross(helper).normalized();
}

// Liu et al.'s two-step ellipsoid (their Alg. 2 in 3-D): the major axis is the segment; the
// second axis is shrunk until no point is inside, then the third axis, orthogonal to the
// point that stopped the second, is grown back as far as the points allow.
bool fit_ellipsoid(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, double box_extent,
                   const std::vector<Eigen::Vector3d>& points, double axial_margin,
                   SegmentEllipsoid& e) {
  const Eigen::Vector3d d = p2 - p1;
  const double length = d.norm();
  const Eigen::Vector3d e1 = length > 0 ? Eigen::Vector3d(d / length) : Eigen::Vector3d::UnitX();
  const double a = 0.5 * length + axial_margin;
  const double b0 = std::max(a, box_extent);
  e.center = 0.5 * (p1 + p2);

  // Step 1: the smallest second axis over points within the axial slab |x| < a.
  double b = b0;
  Eigen::Vector3d stopper = Eigen::Vector3d::Zero();
  bool stopped = false;
  for (const auto& p : points) {
    const Eigen::Vector3d r = p - e.center;
    const double x = r.dot(e1);
    const double slack = 1.0 - (x * x) / (a * a);
    if (slack <= 0) continue;
    const Eigen::Vector3d perp = r - x * e1;
    const double bp = perp.norm() / std::sqrt(slack);
    if (bp < b) {
      b = bp;
      stopper = perp;
      stopped = true;
    }
  }
  if (b < 1e-6) return false;  // a point on the segment: the path crosses an obstacle
  const Eigen::Vector3d e2 = stopped ? Eigen::Vector3d(stopper.normalized()) : orthogonal(e1);
  const Eigen::Vector3d e3 = e1.cross(e2);

  // Step 2: grow the third axis from b while no point enters.
  double c = b0;
  for (const auto& p : points) {
    const Eigen::Vector3d r = p - e.center;
    const double x = r.dot(e1), y = r.dot(e2), z = r.dot(e3);
    const double slack = 1.0 - (x * x) / (a * a) - (y * y) / (b * b);
    if (slack <= 0) continue;
    c = std::min(c, std::abs(z) / std::sqrt(slack));
  }
  e.R.col(0) = e1;
  e.R.col(1) = e2;
  e.R.col(2) = e3;
  e.axes = Eigen::Vector3d(a, b, std::max(b, c));
  return true;
}

}  // namespace

bool decompose_segment(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                       const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       const std::vector<Eigen::Vector3d>& points,
                       const SegmentDecompositionOptions& options, SegmentDecomposition& out) {
  const double box_extent = 0.5 * (hi - lo).maxCoeff();
  SegmentEllipsoid& e = out.ellipsoid;
  if (!fit_ellipsoid(p1, p2, box_extent, points, options.axial_margin, e)) return false;

  const size_t n = points.size();
  out.distance.resize(n);
  out.order.resize(n);
  for (size_t i = 0; i < n; ++i) out.distance[i] = e.distance(points[i]);
  std::iota(out.order.begin(), out.order.end(), 0);

  // Nearest remaining point first: it gets the tangent plane of the ellipsoid inflated to reach
  // it, and every point beyond that plane is dropped (Liu et al., Alg. 3). Planes cut away most
  // points at once, so this is a few linear passes rather than a sort.
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  const Eigen::Matrix3d metric =
      e.R * e.axes.cwiseInverse().cwiseAbs2().asDiagonal() * e.R.transpose();
  size_t active = n;
  while (active > 0) {
    size_t best = 0;
    for (size_t k = 1; k < active; ++k) {
      const int i = out.order[k], b = out.order[best];
      if (out.distance[i] < out.distance[b] || (out.distance[i] == out.distance[b] && i < b))
        best = k;
    }
    const Eigen::Vector3d& p = points[out.order[best]];
    const Eigen::Vector3d normal = (metric * (p - e.center)).normalized();
    const double offset = normal.dot(p);
    normals.push_back(normal);
    offsets.push_back(offset);
    size_t kept = 0;
    for (size_t k = 0; k < active; ++k)
      if (normal.dot(points[out.order[k]]) < offset - 1e-12) out.order[kept++] = out.order[k];
    active = kept;
  }

  const int m = static_cast<int>(normals.size());
  Polytope full;
  full.A.resize(m + 6, 3);
  full.b.resize(m + 6);
  for (int k = 0; k < m; ++k) {
    // Pull the plane in so its obstacle point is strictly outside, but never past half the
    // gap to the segment, which stays strictly inside.
    const double gap = offsets[k] - std::max(normals[k].dot(p1), normals[k].dot(p2));
    if (!(gap > 0)) return false;  // only when a point touches the segment
    const double shift =
        std::min(std::max(options.obstacle_radius, options.min_clearance), 0.5 * gap);
    full.A.row(k) = normals[k].transpose();
    full.b(k) = offsets[k] - shift;
  }
  for (int axis = 0; axis < 3; ++axis) {
    full.A.row(m + 2 * axis) = Eigen::RowVector3d::Unit(axis);
    full.b(m + 2 * axis) = hi(axis);
    full.A.row(m + 2 * axis + 1) = -Eigen::RowVector3d::Unit(axis);
    full.b(m + 2 * axis + 1) = -lo(axis);
  }
  out.polytope = remove_redundant(full);
  return true;
}

}  // namespace mpb

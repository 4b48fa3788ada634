#include "mpbench/map/scene.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

// Box faces are half-open, [lo, hi), with a tolerance far below any cell size: a cell centre
// that falls exactly on a face (a 0.2 m maze wall centred on a grid line, rasterised at 0.2 m)
// then counts on one side only, whatever the rounding, so a wall t thick covers exactly t / res
// cells when t is a multiple of the resolution.
constexpr double kFaceTol = 1e-9;

bool in_half_open(double u, double half) {
  return u >= -half - kFaceTol && u < half - kFaceTol;
}

// Bounding box of an oriented box: half extent along world axis i is sum_j |R_ij| h_j.
Eigen::AlignedBox3d oriented_box_bounds(const Eigen::Vector3d& c, const Eigen::Matrix3d& R,
                                        const Eigen::Vector3d& h) {
  const Eigen::Vector3d e = R.cwiseAbs() * h;
  return {c - e, c + e};
}

}  // namespace

bool WallBox::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = rotation.transpose() * (p - center);
  return in_half_open(u.x(), half_extents.x()) && in_half_open(u.y(), half_extents.y()) &&
         in_half_open(u.z(), half_extents.z());
}
Eigen::AlignedBox3d WallBox::bounds() const {
  return oriented_box_bounds(center, rotation, half_extents);
}

bool Cylinder::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = rotation.transpose() * (p - center);
  return in_half_open(u.z(), half_height) && u.x() * u.x() + u.y() * u.y() <= radius * radius;
}
Eigen::AlignedBox3d Cylinder::bounds() const {
  // Along world axis i the disc reaches radius * sqrt(1 - axis_i^2), the axis half_height*|axis_i|.
  const Eigen::Vector3d axis = rotation.col(2);
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i)
    e[i] =
        radius * std::sqrt(std::max(0.0, 1 - axis[i] * axis[i])) + half_height * std::abs(axis[i]);
  return {center - e, center + e};
}

bool Ellipsoid::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = rotation.transpose() * (p - center);
  return u.cwiseQuotient(semi_axes).squaredNorm() <= 1.0;
}
Eigen::AlignedBox3d Ellipsoid::bounds() const {
  // Support function of an ellipsoid: half extent along axis i is |diag(a) R^T e_i|.
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) e[i] = rotation.row(i).transpose().cwiseProduct(semi_axes).norm();
  return {center - e, center + e};
}

bool ConvexPolytope::contains(const Eigen::Vector3d& p) const {
  // Column-major A: row k is (A[k], A[k + n], A[k + 2n]); plain loads beat row expressions here.
  const Eigen::Index n = A.rows();
  const double* a = A.data();
  for (Eigen::Index k = 0; k < n; ++k)
    if (a[k] * p.x() + a[k + n] * p.y() + a[k + 2 * n] * p.z() > b[k]) return false;
  return true;
}

bool Ring::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = rotation.transpose() * (p - center);
  const double rho = std::sqrt(u.x() * u.x() + u.y() * u.y()) - major_radius;
  return rho * rho + u.z() * u.z() <= minor_radius * minor_radius;
}
Eigen::AlignedBox3d Ring::bounds() const {
  const Eigen::Vector3d normal = rotation.col(2);
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i)
    e[i] = major_radius * std::sqrt(std::max(0.0, 1 - normal[i] * normal[i])) + minor_radius;
  return {center - e, center + e};
}

bool Gate::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = rotation.transpose() * (p - center);
  if (!in_half_open(u.x(), half_width) || !in_half_open(u.y(), half_depth) ||
      !in_half_open(u.z(), half_height))
    return false;
  const bool in_opening =
      in_half_open(u.x(), half_width - bar) && in_half_open(u.z(), half_height - bar);
  return !in_opening;
}
Eigen::AlignedBox3d Gate::bounds() const {
  return oriented_box_bounds(center, rotation,
                             Eigen::Vector3d(half_width, half_depth, half_height));
}

bool primitive_contains(const Primitive& primitive, const Eigen::Vector3d& p) {
  return std::visit([&](const auto& s) { return s.contains(p); }, primitive);
}

Eigen::AlignedBox3d primitive_bounds(const Primitive& primitive) {
  return std::visit([](const auto& s) { return s.bounds(); }, primitive);
}

size_t rasterize_into(const Primitive& primitive, VoxelMap& map) {
  return std::visit(
      [&map](const auto& shape) -> size_t {
        const Eigen::AlignedBox3d box = shape.bounds();
        const double res = map.resolution();
        const Eigen::Vector3d& o = map.origin();
        const Eigen::Vector3i& dims = map.dims();
        // Cells whose centre o + (i + 0.5) res can lie in [lo, hi].
        Eigen::Vector3i lo, hi;
        for (int a = 0; a < 3; ++a) {
          const double l = std::ceil((box.min()[a] - o[a]) / res - 0.5 - 1e-9);
          const double h = std::floor((box.max()[a] - o[a]) / res - 0.5 + 1e-9);
          lo[a] = static_cast<int>(std::clamp(l, 0.0, double(dims[a])));
          hi[a] = static_cast<int>(std::clamp(h, -1.0, double(dims[a] - 1)));
          if (hi[a] < lo[a]) return 0;
        }
        auto& occ = map.occupancy();
        size_t added = 0;
        for (int z = lo.z(); z <= hi.z(); ++z)
          for (int y = lo.y(); y <= hi.y(); ++y) {
            size_t k = map.linear(Eigen::Vector3i(lo.x(), y, z));
            // Centres computed exactly as VoxelMap::to_center does (no accumulated sum), so
            // every caller agrees on which side of a face a centre falls.
            Eigen::Vector3d c = map.to_center(Eigen::Vector3i(lo.x(), y, z));
            for (int x = lo.x(); x <= hi.x(); ++x, ++k) {
              c.x() = o.x() + (x + 0.5) * res;
              if (occ[k] || !shape.contains(c)) continue;
              occ[k] = 1;
              ++added;
            }
          }
        return added;
      },
      primitive);
}

VoxelMap rasterize(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                   double resolution) {
  VoxelMap map = VoxelMap::covering(origin, size, resolution);
  for (const auto& p : scene.primitives) rasterize_into(p, map);
  return map;
}

Eigen::Matrix3d yaw_rotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace mpb

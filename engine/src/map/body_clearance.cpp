#include "mpbench/map/body_clearance.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {

double point_clearance(const VoxelMap& obstacles, const Eigen::Vector3d& p, double horizon) {
  if (!p.allFinite() || !obstacles.contains(p)) return 0;
  const Eigen::Vector3i top = obstacles.dims() - Eigen::Vector3i::Ones();
  const Eigen::Vector3i lo = obstacles.to_index(p.array() - horizon).cwiseMax(0).cwiseMin(top);
  const Eigen::Vector3i hi = obstacles.to_index(p.array() + horizon).cwiseMax(0).cwiseMin(top);
  const double res = obstacles.resolution();
  double best2 = horizon * horizon;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        if (!obstacles.occupied(i)) continue;
        const Eigen::Vector3d box_lo = obstacles.origin() + i.cast<double>() * res;
        const Eigen::Vector3d gap =
            (box_lo - p).cwiseMax(p - (box_lo.array() + res).matrix()).cwiseMax(0.0);
        best2 = std::min(best2, gap.squaredNorm());
      }
  return std::sqrt(best2);
}

double face_distance(const VoxelMap& map, const Eigen::Vector3d& p) {
  if (!p.allFinite()) return 0;
  const double d = std::min((p - map.origin()).minCoeff(), (map.max_corner() - p).minCoeff());
  return std::max(d, 0.0);
}

bool FaceMargins::kept_by(const VoxelMap& map, const Eigen::Vector3d& p) const {
  return ((p - map.origin()).array() >= lo.array()).all() &&
         ((map.max_corner() - p).array() >= hi.array()).all();
}

VoxelMap inflated_with_faces(const VoxelMap& map, double radius, const FaceMargins& faces) {
  VoxelMap out = map.inflated(radius);
  if (!faces.any() || out.cell_count() == 0) return out;
  // The same rounding as VoxelMap::inflated: within reach when (d / res)^2 <= (r / res)^2
  // (1 + 1e-12); the outside cell's centre is (i + 1) cells from cell i's. Compared as doubles,
  // so a margin of many cells (or an infinite one) blocks every cell without overflowing.
  const double res = map.resolution();
  auto reach = [&](double margin, int i) {
    if (!(margin > 0)) return false;
    const double r_cells = margin / res, from_face = static_cast<double>(i) + 1;
    return from_face * from_face <= r_cells * r_cells * (1 + 1e-12);
  };
  const Eigen::Vector3i& d = out.dims();
  auto near_face = [&](int axis, int i) {
    return reach(faces.lo[axis], i) || reach(faces.hi[axis], d[axis] - 1 - i);
  };
  size_t k = 0;
  for (int z = 0; z < d.z(); ++z) {
    const bool z_near = near_face(2, z);
    for (int y = 0; y < d.y(); ++y) {
      const bool yz_near = z_near || near_face(1, y);
      for (int x = 0; x < d.x(); ++x, ++k)
        if (yz_near || near_face(0, x)) out.set_occupied(k);
    }
  }
  return out;
}

}  // namespace mpb

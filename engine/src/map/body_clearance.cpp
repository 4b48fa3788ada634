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

}  // namespace mpb

#include "mpbench/map/ecs.hpp"

#include <cmath>

#include "mpbench/map/distance_transform.hpp"

namespace mpb {

Ecs compute_ecs(const VoxelMap& grid) {
  Ecs ecs;
  ecs.radius = grid.resolution();
  ecs.cells = grid.cell_count();
  ecs.occupied = grid.occupied_count();
  if (ecs.cells == 0) return ecs;
  // Density (paper eq. 1): r^3 N / (s_x s_y s_z) = occupied cells / all cells.
  ecs.density = static_cast<double>(ecs.occupied) / static_cast<double>(ecs.cells);
  if (ecs.occupied == 0) return ecs;  // no obstacles: clutter and structure 0

  // Clutter (eq. 2): r over the largest distance from a free cell centre to its nearest
  // occupied cell centre. The EDT is seeded by occupied cells only, so the box walls are not
  // obstacles. In cell units the distance is d / r, hence clutter = 1 / sqrt(max d2).
  const std::vector<uint8_t>& occ = grid.occupancy();
  if (ecs.occupied < ecs.cells) {
    const std::vector<double> d2 = squared_distance_transform(occ, grid.dims());
    double max_d2 = 0;
    for (size_t k = 0; k < d2.size(); ++k)
      if (!occ[k] && d2[k] > max_d2) max_d2 = d2[k];
    ecs.clutter = 1.0 / std::sqrt(max_d2);
  } else {
    ecs.clutter = 1.0;  // no free cell at all: the robot cannot even stand in the map
  }

  // Structure (eq. 3): occupied cells with a free face neighbour inside the box. A neighbour
  // outside the box is neither free nor occupied, so it does not make a cell "surface".
  const Eigen::Vector3i& n = grid.dims();
  const size_t sx = 1, sy = static_cast<size_t>(n.x()), sz = sy * static_cast<size_t>(n.y());
  size_t surface = 0;
  size_t k = 0;
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y)
      for (int x = 0; x < n.x(); ++x, ++k) {
        if (!occ[k]) continue;
        const bool exposed = (x > 0 && !occ[k - sx]) || (x + 1 < n.x() && !occ[k + sx]) ||
                             (y > 0 && !occ[k - sy]) || (y + 1 < n.y() && !occ[k + sy]) ||
                             (z > 0 && !occ[k - sz]) || (z + 1 < n.z() && !occ[k + sz]);
        if (exposed) ++surface;
      }
  ecs.structure = static_cast<double>(surface) / static_cast<double>(ecs.occupied);
  return ecs;
}

nlohmann::json to_json(const Ecs& ecs) {
  return {{"density", ecs.density}, {"clutter", ecs.clutter}, {"structure", ecs.structure},
          {"radius", ecs.radius},   {"cells", ecs.cells},     {"occupied", ecs.occupied}};
}

}  // namespace mpb

#include "mpbench/frontend/goal_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace mpb {

GoalDistance::GoalDistance(const VoxelMap& map, const Eigen::Vector3d& goal, double goal_radius,
                           double cell) {
  const int factor = std::max(1, static_cast<int>(std::lround(cell / map.resolution())));
  cell_ = factor * map.resolution();
  origin_ = map.origin();
  extent_ = map.size();
  const Eigen::Vector3i& fine = map.dims();
  dims_ = (fine.array() + factor - 1) / factor;
  constexpr float kInf = std::numeric_limits<float>::infinity();

  // A padded grid (one blocked layer of cubes around the map), so neighbours need no bounds
  // tests. A cube is free when any of its map cells is.
  const int px = dims_.x() + 2, py = dims_.y() + 2, pz = dims_.z() + 2;
  const auto padded = [&](int x, int y, int z) {
    return static_cast<size_t>(x + 1) + static_cast<size_t>(px) * (y + 1) +
           static_cast<size_t>(px) * py * (z + 1);
  };
  std::vector<uint8_t> free(static_cast<size_t>(px) * py * pz, 0);
  const uint8_t* occupied = map.occupancy().data();
  for (int z = 0; z < fine.z(); ++z)
    for (int y = 0; y < fine.y(); ++y) {
      uint8_t* row = &free[padded(0, y / factor, z / factor)];
      const uint8_t* cells = occupied + static_cast<size_t>(fine.x()) * (y + fine.y() * z);
      for (int x0 = 0, cx = 0; x0 < fine.x(); x0 += factor, ++cx) {
        const int x1 = std::min(fine.x(), x0 + factor);
        for (int x = x0; x < x1; ++x)
          if (!cells[x]) {
            row[cx] = 1;
            break;
          }
      }
    }

  // Dijkstra with integer step costs (1000, 1414, 1732 per cube) and a bucket queue of width
  // 1000, the cheapest step: every cube in the lowest bucket is final when it is taken
  // (Dinitz), and a step moves a cube at most two buckets on, so three buckets are a ring.
  std::vector<uint32_t> dist(free.size(), UINT32_MAX);
  std::array<std::vector<int32_t>, 3> buckets;
  constexpr uint32_t kWidth = 1000;
  auto push = [&](size_t c, uint32_t d) {
    dist[c] = d;
    buckets[(d / kWidth) % 3].push_back(static_cast<int32_t>(c));
  };

  // Seeds: free cubes whose box meets the goal ball.
  const Eigen::Vector3i lo =
      ((goal.array() - goal_radius - origin_.array()) / cell_).floor().cast<int>().max(0).matrix();
  const Eigen::Vector3i hi = ((goal.array() + goal_radius - origin_.array()) / cell_)
                                 .floor()
                                 .cast<int>()
                                 .min(dims_.array() - 1)
                                 .matrix();
  size_t queued = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3d box_lo = origin_ + cell_ * Eigen::Vector3d(x, y, z);
        const Eigen::Vector3d nearest =
            goal.cwiseMax(box_lo).cwiseMin(box_lo + Eigen::Vector3d::Constant(cell_));
        const size_t c = padded(x, y, z);
        if ((nearest - goal).norm() > goal_radius || !free[c]) continue;
        push(c, 0);
        ++queued;
      }

  std::array<int64_t, 26> offset{};
  std::array<uint32_t, 26> cost{};
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int order = dx * dx + dy * dy + dz * dz;
        if (order == 0) continue;
        offset[n] = dx + static_cast<int64_t>(px) * dy + static_cast<int64_t>(px) * py * dz;
        cost[n++] = order == 1 ? 1000 : order == 2 ? 1414 : 1732;
      }
  for (uint32_t level = 0; queued > 0; ++level) {
    std::vector<int32_t>& bucket = buckets[level % 3];
    // The bucket grows while it is drained only by cubes of later levels (steps cost >= width).
    for (size_t i = 0; i < bucket.size(); ++i) {
      const auto c = static_cast<size_t>(bucket[i]);
      --queued;
      const uint32_t d = dist[c];
      if (d / kWidth != level) continue;  // stale: improved into an earlier bucket, then taken
      for (int k = 0; k < 26; ++k) {
        const auto m = static_cast<size_t>(static_cast<int64_t>(c) + offset[k]);
        const uint32_t nd = d + cost[k];
        if (free[m] && nd < dist[m]) {
          push(m, nd);
          ++queued;
        }
      }
    }
    bucket.clear();
  }

  distance_.assign(static_cast<size_t>(dims_.x()) * dims_.y() * dims_.z(), kInf);
  size_t k = 0;
  for (int z = 0; z < dims_.z(); ++z)
    for (int y = 0; y < dims_.y(); ++y)
      for (int x = 0; x < dims_.x(); ++x, ++k) {
        const uint32_t d = dist[padded(x, y, z)];
        if (d != UINT32_MAX) distance_[k] = static_cast<float>(d) / kWidth;
      }
}

double GoalDistance::operator()(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin_;
  if ((d.array() < 0).any() || (d.array() >= extent_.array()).any())
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector3i i = (d / cell_).array().floor().cast<int>().min(dims_.array() - 1);
  const size_t k = static_cast<size_t>(i.x()) + static_cast<size_t>(dims_.x()) * i.y() +
                   static_cast<size_t>(dims_.x()) * dims_.y() * i.z();
  return static_cast<double>(distance_[k]) * cell_;
}

}  // namespace mpb

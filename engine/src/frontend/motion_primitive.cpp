#include "mpbench/frontend/motion_primitive.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

int sample_intervals(const MotionPrimitive& m, double spacing) {
  // Speed is linear in t, so its largest value is at an end: a bound on the arc length.
  const double top_speed = std::max(m.v0.norm(), m.velocity(m.duration).norm());
  const double length = top_speed * m.duration;
  return std::max(1, static_cast<int>(std::ceil(length / spacing)));
}

}  // namespace

std::vector<Eigen::Vector3d> MotionPrimitive::samples(double spacing) const {
  const int n = sample_intervals(*this, spacing);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) out.push_back(position(k == n ? duration : duration * k / n));
  return out;
}

bool MotionPrimitive::collision_free(const VoxelMap& map, double spacing) const {
  const int n = sample_intervals(*this, spacing);
  Eigen::Vector3d prev = p0;
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d next = position(k == n ? duration : duration * k / n);
    if (!map.segment_free(prev, next)) return false;
    prev = next;
  }
  return true;
}

}  // namespace mpb

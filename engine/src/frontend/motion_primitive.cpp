#include "mpbench/frontend/motion_primitive.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

int sample_intervals(const MotionPrimitive& m, double spacing) {
  const double length = m.peak_speed_bound() * m.duration;  // >= the arc length
  return std::max(1, static_cast<int>(std::ceil(length / spacing)));
}

}  // namespace

Eigen::Vector3d MotionPrimitive::peak_speed() const {
  Eigen::Vector3d peak = v0.cwiseAbs().cwiseMax(velocity(duration).cwiseAbs());
  for (int i = 0; i < 3; ++i) {
    if (j[i] == 0) continue;
    const double t = -a0[i] / j[i];  // where v_i' = a0_i + j_i t vanishes
    if (t > 0 && t < duration) peak[i] = std::max(peak[i], std::abs(velocity(t)[i]));
  }
  return peak;
}

double MotionPrimitive::peak_speed_bound() const {
  if (j.isZero()) return std::max(v0.norm(), velocity(duration).norm());
  return peak_speed().norm();
}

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

#include "mpbench/sim/clearance_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpbench/map/distance_transform.hpp"
#include "mpbench/sim/spatial_sampling.hpp"

namespace mpb {

struct ClearanceMap::Accumulator {
  double radius, horizon;
  CollisionReport report;

  void add(const ClearanceMap& m, const Eigen::Vector3d& p, double t) {
    const double c = m.clearance(p, horizon);
    ++report.samples;
    report.min_clearance_m = std::min(report.min_clearance_m, c);
    if (report.collision) return;
    if (c < radius || !m.map_.contains(p)) {
      report.collision = true;
      report.t_first = t;
    }
  }
};

ClearanceMap::ClearanceMap(const VoxelMap& uninflated, bool floor_is_obstacle)
    : map_(uninflated), cap_m_(uninflated.size().norm()), floor_is_obstacle_(floor_is_obstacle) {
  const std::vector<double> d2 = squared_distance_transform(map_.occupancy(), map_.dims());
  centre_distance_m_.resize(d2.size());
  for (size_t k = 0; k < d2.size(); ++k)
    centre_distance_m_[k] = static_cast<float>(std::sqrt(d2[k]) * map_.resolution());
}

double ClearanceMap::clearance(const Eigen::Vector3d& p, double horizon) const {
  if (!p.allFinite() || !map_.contains(p)) return 0;
  const double c = obstacle_clearance(p, horizon);
  return floor_is_obstacle_ ? std::min(c, p.z() - map_.origin().z()) : c;
}

double ClearanceMap::obstacle_clearance(const Eigen::Vector3d& p, double horizon) const {
  const double res = map_.resolution();
  const Eigen::Vector3i cell = map_.to_index(p);
  if (!map_.in_bounds(cell)) return 0;  // on the far face, by rounding
  // For any occupied box B: dist(p, B) >= |centre(p's cell) - centre(B)| - sqrt(3) res, since p
  // and B's nearest point are each within half a cell diagonal of the respective centres. The
  // float storage costs < 1e-6 relative; the slack covers it.
  const double centre = centre_distance_m_[map_.linear(cell)];
  const double bound = centre - std::sqrt(3.0) * res - 1e-6 * (1 + centre);
  if (!std::isfinite(bound)) return cap_m_;
  if (bound >= horizon) return std::min(bound, cap_m_);

  // Every box closer than `horizon` meets the cube of half-width horizon around p.
  const Eigen::Vector3i lo = map_.to_index(p.array() - horizon).cwiseMax(0);
  const Eigen::Vector3i hi =
      map_.to_index(p.array() + horizon).cwiseMin(map_.dims() - Eigen::Vector3i::Ones());
  const Eigen::Vector3d origin = map_.origin();
  double best2 = horizon * horizon;
  bool found = false;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        if (!map_.occupied(i)) continue;
        const Eigen::Vector3d box_lo = origin + i.cast<double>() * res;
        const Eigen::Vector3d gap =
            (box_lo - p).cwiseMax(p - (box_lo.array() + res).matrix()).cwiseMax(0.0);
        const double d2 = gap.squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          found = true;
        }
      }
  if (found) return std::sqrt(best2);
  return std::min(std::max(horizon, bound), cap_m_);
}

CollisionReport ClearanceMap::check(const Trajectory& traj, double robot_radius,
                                    double max_step_m) const {
  Accumulator acc{robot_radius, robot_radius + 2 * map_.resolution(), {}};
  acc.report.min_clearance_m = std::numeric_limits<double>::infinity();
  if (traj.empty() || !(max_step_m > 0)) {
    acc.report.min_clearance_m = 0;
    return acc.report;
  }
  for (const double t : spatial_sample_times(traj, max_step_m)) acc.add(*this, traj.position(t), t);
  if (!std::isfinite(acc.report.min_clearance_m)) acc.report.min_clearance_m = cap_m_;
  return acc.report;
}

CollisionReport ClearanceMap::check_path(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<double>& times, double robot_radius,
                                         double max_step_m) const {
  Accumulator acc{robot_radius, robot_radius + 2 * map_.resolution(), {}};
  acc.report.min_clearance_m = std::numeric_limits<double>::infinity();
  if (points.empty() || !(max_step_m > 0)) {
    acc.report.min_clearance_m = 0;
    return acc.report;
  }
  const bool timed = times.size() == points.size();
  auto time_of = [&](size_t k, double frac) {
    if (!timed) return static_cast<double>(k);
    return k + 1 < times.size() ? times[k] + frac * (times[k + 1] - times[k]) : times[k];
  };
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    const Eigen::Vector3d d = points[k + 1] - points[k];
    const double len = d.norm();
    const int n =
        std::isfinite(len) ? std::max(1, static_cast<int>(std::ceil(len / max_step_m))) : 1;
    for (int s = 0; s < n; ++s) {
      const double frac = static_cast<double>(s) / n;
      acc.add(*this, points[k] + frac * d, time_of(k, frac));
    }
  }
  acc.add(*this, points.back(), time_of(points.size() - 1, 0));
  if (!std::isfinite(acc.report.min_clearance_m)) acc.report.min_clearance_m = cap_m_;
  return acc.report;
}

}  // namespace mpb

#include "mpbench/corridor/box_clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace mpb {
namespace {

double point_box_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                           const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

// Whether one face of `polytope` keeps the box centred at `centre` (half-edge h) at least
// `clearance` outside: a . x >= b + clearance |a| for every x of the box.
bool beyond_a_face(const Polytope& polytope, const Eigen::Vector3d& centre, double h,
                   double clearance) {
  for (int f = 0; f < polytope.faces(); ++f) {
    const Eigen::RowVector3d a = polytope.A.row(f);
    if (a.dot(centre) - h * a.lpNorm<1>() - clearance * a.norm() >= polytope.b(f)) return true;
  }
  return false;
}

}  // namespace

SegmentBoxClosest segment_box_closest(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = b - a;
  // Where the segment crosses a face plane of the box the active terms change.
  std::array<double, 8> breaks{};
  int n = 0;
  breaks[n++] = 0;
  for (int k = 0; k < 3; ++k) {
    if (d(k) == 0) continue;
    for (double bound : {lo(k), hi(k)}) {
      const double t = (bound - a(k)) / d(k);
      if (t > 0 && t < 1) breaks[n++] = t;
    }
  }
  breaks[n++] = 1;
  for (int i = 1; i < n; ++i)  // insertion sort of at most 8 values
    for (int j = i; j > 0 && breaks[j - 1] > breaks[j]; --j) std::swap(breaks[j - 1], breaks[j]);
  double best_t = 0, best = point_box_distance2(a, lo, hi);
  auto consider = [&](double t) {
    const double g = point_box_distance2(a + t * d, lo, hi);
    if (g < best) {
      best = g;
      best_t = t;
    }
  };
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = breaks[i], t1 = breaks[i + 1];
    consider(t1);
    // Inside the piece each axis is below, inside or above the box throughout: the squared
    // distance is sum (a_k + t d_k - bound_k)^2 over the axes outside, a quadratic in t.
    const Eigen::Vector3d mid = a + 0.5 * (t0 + t1) * d;
    double A = 0, B = 0;
    for (int k = 0; k < 3; ++k) {
      const double bound = mid(k) < lo(k) ? lo(k) : mid(k) > hi(k) ? hi(k) : NAN;
      if (std::isnan(bound)) continue;
      A += d(k) * d(k);
      B += 2 * d(k) * (a(k) - bound);
    }
    if (A > 0) consider(std::clamp(-B / (2 * A), t0, t1));
  }
  SegmentBoxClosest out;
  out.on_segment = a + best_t * d;
  out.on_box = out.on_segment.cwiseMax(lo).cwiseMin(hi);
  out.distance = std::sqrt(best);
  return out;
}

double segment_clearance(const VoxelMap& obstacles, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double horizon) {
  if (obstacles.cell_count() == 0) return horizon;
  const double res = obstacles.resolution();
  const Eigen::Vector3d d = b - a;
  int k = 0;  // the dominant axis: cells are visited slab by slab along it
  d.cwiseAbs().maxCoeff(&k);
  const int u = (k + 1) % 3, v = (k + 2) % 3;
  const Eigen::Vector3d origin = obstacles.origin();
  const Eigen::Vector3i& dims = obstacles.dims();
  auto cell_of = [&](int axis, double x) {
    return std::clamp(static_cast<int>(std::floor((x - origin(axis)) / res)), 0, dims(axis) - 1);
  };
  const double reach = horizon + res;  // a box within horizon has its cell's slab this close
  const int i0 = cell_of(k, std::min(a(k), b(k)) - reach);
  const int i1 = cell_of(k, std::max(a(k), b(k)) + reach);
  double best = horizon;
  Eigen::Vector3i cell;
  for (int i = i0; i <= i1; ++i) {
    // The part of the segment within `reach` of slab i along the dominant axis.
    const double s0 = origin(k) + i * res - reach, s1 = origin(k) + (i + 1) * res + reach;
    double t0 = 0, t1 = 1;
    if (d(k) != 0) {
      t0 = std::clamp((s0 - a(k)) / d(k), 0.0, 1.0);
      t1 = std::clamp((s1 - a(k)) / d(k), 0.0, 1.0);
      if (t0 > t1) std::swap(t0, t1);
    } else if (a(k) < s0 || a(k) > s1) {
      continue;
    }
    const Eigen::Vector3d p0 = a + t0 * d, p1 = a + t1 * d;
    const int ju0 = cell_of(u, std::min(p0(u), p1(u)) - reach);
    const int ju1 = cell_of(u, std::max(p0(u), p1(u)) + reach);
    const int jv0 = cell_of(v, std::min(p0(v), p1(v)) - reach);
    const int jv1 = cell_of(v, std::max(p0(v), p1(v)) + reach);
    cell(k) = i;
    for (int jv = jv0; jv <= jv1; ++jv)
      for (int ju = ju0; ju <= ju1; ++ju) {
        cell(u) = ju;
        cell(v) = jv;
        if (!obstacles.occupied(cell)) continue;
        const Eigen::Vector3d lo = origin + cell.cast<double>() * res;
        const double gap =
            segment_box_closest(a, b, lo, lo + Eigen::Vector3d::Constant(res)).distance;
        best = std::min(best, gap);
      }
  }
  return best;
}

double keep_boxes_clear(Polytope& polytope, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const std::vector<Eigen::Vector3d>& box_lo, double size, double clearance,
                        int& added) {
  added = 0;
  const double h = 0.5 * size;
  const Eigen::Vector3d extent = Eigen::Vector3d::Constant(size);
  struct Near {
    SegmentBoxClosest closest;
    Eigen::Vector3d centre;
  };
  std::vector<Near> near;
  for (const Eigen::Vector3d& lo : box_lo) {
    const Eigen::Vector3d centre = lo.array() + h;
    if (beyond_a_face(polytope, centre, h, clearance)) continue;
    near.push_back({segment_box_closest(a, b, lo, lo + extent), centre});
  }
  // Nearest first: its plane is the tightest, and often puts farther boxes beyond it too.
  std::stable_sort(near.begin(), near.end(), [](const Near& x, const Near& y) {
    return x.closest.distance < y.closest.distance;
  });
  double achieved = clearance;
  for (const Near& box : near) {
    if (beyond_a_face(polytope, box.centre, h, clearance)) continue;
    const double gap = box.closest.distance;
    if (!(gap > 0)) return 0;  // the segment touches the box: nothing can keep it clear
    const double keep = gap > clearance + 1e-4 ? clearance : std::max(0.5 * gap, gap - 1e-4);
    // The box lies beyond the plane through its closest point normal to the gap (the plane
    // supports the box there), and the segment lies gap before it.
    const Eigen::Vector3d normal = (box.closest.on_box - box.closest.on_segment) / gap;
    const Eigen::Index rows = polytope.A.rows();
    polytope.A.conservativeResize(rows + 1, Eigen::NoChange);
    polytope.b.conservativeResize(rows + 1);
    polytope.A.row(rows) = normal.transpose();
    polytope.b(rows) = normal.dot(box.closest.on_box) - keep;
    achieved = std::min(achieved, keep);
    ++added;
  }
  return achieved;
}

}  // namespace mpb

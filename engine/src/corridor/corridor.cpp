#include "mpbench/corridor/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mpbench/corridor/box_clearance.hpp"
#include "mpbench/corridor/ellipsoid_decomposition.hpp"

namespace mpb {
namespace {

constexpr size_t kLookahead = 64;    // path points tried per kept point
constexpr double kFaceSlack = 1e-4;  // m a local box keeps beyond a segment close to a map face

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + s * d - p).norm();
}

std::string format_point(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return text;
}

// Occupied cell centres inside the closed box [lo, hi].
void gather_points(const VoxelMap& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   std::vector<Eigen::Vector3d>& points) {
  points.clear();
  const Eigen::Vector3i zero = Eigen::Vector3i::Zero();
  const Eigen::Vector3i top = map.dims() - Eigen::Vector3i::Ones();
  const Eigen::Vector3i i0 = map.to_index(lo).cwiseMax(zero).cwiseMin(top);
  const Eigen::Vector3i i1 = map.to_index(hi).cwiseMax(zero).cwiseMin(top);
  for (int z = i0.z(); z <= i1.z(); ++z)
    for (int y = i0.y(); y <= i1.y(); ++y)
      for (int x = i0.x(); x <= i1.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        if (!map.occupied(i)) continue;
        const Eigen::Vector3d c = map.to_center(i);
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) points.push_back(c);
      }
}

// Lower corners of the occupied cells whose boxes meet [lo, hi].
void gather_boxes(const VoxelMap& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                  std::vector<Eigen::Vector3d>& boxes) {
  boxes.clear();
  const Eigen::Vector3i zero = Eigen::Vector3i::Zero();
  const Eigen::Vector3i top = map.dims() - Eigen::Vector3i::Ones();
  const Eigen::Vector3i i0 = map.to_index(lo).cwiseMax(zero).cwiseMin(top);
  const Eigen::Vector3i i1 = map.to_index(hi).cwiseMax(zero).cwiseMin(top);
  const double res = map.resolution();
  for (int z = i0.z(); z <= i1.z(); ++z)
    for (int y = i0.y(); y <= i1.y(); ++y)
      for (int x = i0.x(); x <= i1.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        if (map.occupied(i)) boxes.push_back(map.to_center(i).array() - 0.5 * res);
      }
}

}  // namespace

std::vector<Eigen::Vector3d> simplify_path(const VoxelMap& map,
                                           const std::vector<Eigen::Vector3d>& path,
                                           const CorridorOptions& options,
                                           const BodyClearance& body) {
  const double need = body.radius + options.clearance_margin;
  // A chord replaces path points only when it is as safe as they are: free on the inflated map
  // and, with a body, clear of the obstacle boxes by radius + margin.
  auto chord_ok = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    if (!map.segment_free(a, b)) return false;
    return !body.obstacles || segment_clearance(*body.obstacles, a, b, need) >= need;
  };
  // Drop repeated points first: a zero-length segment has no direction to decompose along.
  std::vector<Eigen::Vector3d> unique;
  for (const auto& p : path)
    if (unique.empty() || (p - unique.back()).norm() > 1e-9) unique.push_back(p);
  if (unique.size() < 2) return unique;

  // Greedy: from each kept point, reach the farthest point whose chord is collision-free and,
  // without shortcutting, whose skipped points all lie within merge_tolerance of the chord.
  std::vector<Eigen::Vector3d> merged{unique.front()};
  size_t anchor = 0;
  while (anchor + 1 < unique.size()) {
    size_t best = anchor + 1;
    // Lookahead is capped so the cost stays linear in the path length. The farthest candidate
    // that is close enough (without shortcutting) and whose chord is safe wins; the chords are
    // tried from the farthest down, so the clearance test usually runs once.
    const size_t last = std::min(unique.size() - 1, anchor + kLookahead);
    size_t reach = last;
    for (size_t j = anchor + 2; j <= last && !options.shortcut; ++j) {
      bool close = true;
      for (size_t k = anchor + 1; k < j && close; ++k)
        close =
            distance_to_segment(unique[k], unique[anchor], unique[j]) <= options.merge_tolerance;
      if (!close) {
        reach = j - 1;
        break;
      }
    }
    for (size_t j = reach; j >= anchor + 2; --j)
      if (chord_ok(unique[anchor], unique[j])) {
        best = j;
        break;
      }
    merged.push_back(unique[best]);
    anchor = best;
  }

  std::vector<Eigen::Vector3d> out{merged.front()};
  for (size_t i = 1; i < merged.size(); ++i) {
    const Eigen::Vector3d a = merged[i - 1], b = merged[i];
    const int parts = std::max(
        1,
        static_cast<int>(std::ceil((b - a).norm() / std::max(options.max_segment_length, 1e-3))));
    for (int k = 1; k <= parts; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / parts));
  }
  return out;
}

Result<Corridor> build_corridor(const VoxelMap& map, const std::vector<Eigen::Vector3d>& path,
                                const CorridorOptions& options, const BodyClearance& body) {
  if (map.cell_count() == 0) return invalid_argument("corridor: the map is empty");
  if (!(options.box_margin > 0) || !(options.obstacle_radius >= 0) ||
      !(options.max_segment_length > 0) || !(options.merge_tolerance >= 0) ||
      !(options.clearance_margin >= 0))
    return invalid_argument("corridor: box_margin and max_segment_length must be positive");
  if (body.obstacles &&
      (!(body.radius >= 0) || body.obstacles->cell_count() == 0 ||
       body.obstacles->resolution() != map.resolution() ||
       body.obstacles->origin() != map.origin() || body.obstacles->dims() != map.dims()))
    return invalid_argument(
        "corridor: the obstacle map must have the planning map's grid and the radius be >= 0");
  if (path.empty()) return invalid_argument("corridor: the path is empty");
  for (const auto& p : path) {
    if (!p.allFinite()) return invalid_argument("corridor: the path has a non-finite point");
    if (!map.free(p))
      return invalid_argument("corridor: path point " + format_point(p) +
                              " is outside the map or in an obstacle");
  }

  Corridor corridor;
  corridor.path = simplify_path(map, path, options, body);
  if (corridor.path.size() < 2)
    return invalid_argument("corridor: the path has fewer than two distinct points");

  SegmentDecompositionOptions segment_options;
  segment_options.obstacle_radius = options.obstacle_radius;
  segment_options.axial_margin = std::min(0.25 * map.resolution(), 0.025);
  SegmentDecomposition scratch;
  std::vector<Eigen::Vector3d> points, boxes;
  const double need = body.radius + options.clearance_margin;
  corridor.body_clearance = body.obstacles ? need : 0;
  // The faces the body treats as obstacles (the floor, in the trials) are kept `need` away, as
  // obstacle boxes are: a polytope that reached the floor let GCOPTER fly the robot's centre
  // 2 cm above it. The other faces only bound the centre.
  const FaceMargins& faces = body.faces;
  auto gap = [&](double margin) { return body.obstacles && margin > 0 ? need : 0.0; };
  const Eigen::Vector3d map_lo = map.origin() + faces.lo.unaryExpr(gap);
  const Eigen::Vector3d map_hi = map.max_corner() - faces.hi.unaryExpr(gap);
  corridor.polytopes.reserve(corridor.path.size() - 1);
  for (size_t i = 0; i + 1 < corridor.path.size(); ++i) {
    const Eigen::Vector3d& p1 = corridor.path[i];
    const Eigen::Vector3d& p2 = corridor.path[i + 1];
    const Eigen::Vector3d seg_lo = p1.cwiseMin(p2), seg_hi = p1.cwiseMax(p2);
    // The local box keeps the decomposition cheap and the polytope inside the (shrunk) map box;
    // where the segment itself comes closer to a face, the box keeps what the segment has (less
    // 0.1 mm, as keep_boxes_clear does, so the segment stays inside).
    const Eigen::Vector3d keep_lo = (seg_lo.array() - kFaceSlack).matrix().cwiseMax(map.origin());
    const Eigen::Vector3d keep_hi =
        (seg_hi.array() + kFaceSlack).matrix().cwiseMin(map.max_corner());
    const Eigen::Vector3d lo =
        (seg_lo.array() - options.box_margin).matrix().cwiseMax(map_lo).cwiseMin(keep_lo);
    const Eigen::Vector3d hi =
        (seg_hi.array() + options.box_margin).matrix().cwiseMin(map_hi).cwiseMax(keep_hi);
    for (int axis = 0; axis < 3 && body.obstacles; ++axis) {  // the polytope lies in [lo, hi]
      if (faces.lo[axis] > 0)
        corridor.body_clearance = std::min(corridor.body_clearance, lo[axis] - map.origin()[axis]);
      if (faces.hi[axis] > 0)
        corridor.body_clearance =
            std::min(corridor.body_clearance, map.max_corner()[axis] - hi[axis]);
    }
    gather_points(map, lo, hi, points);
    if (!decompose_segment(p1, p2, lo, hi, points, segment_options, scratch))
      return invalid_argument("corridor: segment " + format_point(p1) + " - " + format_point(p2) +
                              " crosses an obstacle");
    if (body.obstacles) {
      // Every box that could come within `need` of the polytope (which lies in [lo, hi]).
      gather_boxes(*body.obstacles, lo.array() - need, hi.array() + need, boxes);
      int added = 0;
      const double kept = keep_boxes_clear(scratch.polytope, p1, p2, boxes,
                                           body.obstacles->resolution(), need, added);
      corridor.body_clearance = std::min(corridor.body_clearance, kept);
      if (added > 0) scratch.polytope = remove_redundant(scratch.polytope);
    }
    corridor.polytopes.push_back(scratch.polytope);
  }
  return corridor;
}

}  // namespace mpb

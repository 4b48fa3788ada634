#include "mpbench/map/problems.hpp"

#include <algorithm>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

// The grid planners move by d in {-1, 0, 1}^3 only when every cell of the box the move spans is
// free (no corner cutting: JPS, A* and VoxelMap::segment_free all refuse a diagonal between two
// blocked cells). Such a box always holds a staircase of face-neighbour steps from one corner to
// the other, so two cells are joined by legal moves exactly when they are joined by face steps:
// the components of the planners' graph are the 6-connected components.
template <typename F>
void for_each_face_neighbour(const VoxelMap& m, const Eigen::Vector3i& c, F&& f) {
  for (int axis = 0; axis < 3; ++axis)
    for (int step : {-1, 1}) {
      Eigen::Vector3i n = c;
      n[axis] += step;
      if (m.in_bounds(n)) f(m.linear(n));
    }
}

}  // namespace

bool connected(const VoxelMap& inflated, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (inflated.blocked(a) || inflated.blocked(b)) return false;
  const size_t start = inflated.linear(inflated.to_index(a));
  const size_t goal = inflated.linear(inflated.to_index(b));
  if (start == goal) return true;
  std::vector<uint8_t> seen(inflated.cell_count(), 0);
  std::vector<size_t> queue{start};
  seen[start] = 1;
  for (size_t head = 0; head < queue.size(); ++head) {
    bool found = false;
    for_each_face_neighbour(inflated, inflated.unlinear(queue[head]), [&](size_t n) {
      if (seen[n] || inflated.occupied(n)) return;
      seen[n] = 1;
      if (n == goal) found = true;
      queue.push_back(n);
    });
    if (found) return true;
  }
  return false;
}

std::vector<int32_t> free_components(const VoxelMap& inflated) {
  // Two-pass labelling with union-find (one pass over the grid, no queue): each free cell is
  // joined to its 3 already-visited face neighbours; the smaller index becomes the root, so a
  // component's root is its lowest linear index. parent < 0 marks an occupied cell.
  const Eigen::Vector3i& d = inflated.dims();
  const size_t nx = static_cast<size_t>(d.x()), ny = static_cast<size_t>(d.y());
  const size_t n = inflated.cell_count();
  std::vector<int32_t> parent(n);
  auto find = [&](int32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto unite = [&](int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent[b] = a;
    else if (b < a)
      parent[a] = b;
  };
  // Face neighbours that come earlier in linear order: below, behind, to the left.
  size_t k = 0;
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x, ++k) {
        if (inflated.occupied(k)) {
          parent[k] = -1;
          continue;
        }
        parent[k] = static_cast<int32_t>(k);
        const int32_t self = static_cast<int32_t>(k);
        if (x > 0 && parent[k - 1] >= 0) unite(self, static_cast<int32_t>(k - 1));
        if (y > 0 && parent[k - nx] >= 0) unite(self, static_cast<int32_t>(k - nx));
        if (z > 0 && parent[k - nx * ny] >= 0) unite(self, static_cast<int32_t>(k - nx * ny));
      }
  // Second pass: roots get labels 0, 1, ... in order of first appearance (= lowest index).
  std::vector<int32_t> label(n, -1);
  int32_t next = 0;
  for (size_t c = 0; c < n; ++c) {
    if (parent[c] < 0) continue;
    const int32_t root = find(static_cast<int32_t>(c));
    label[c] = root == static_cast<int32_t>(c) ? next++ : label[root];
  }
  return label;
}

std::vector<Problem> sample_problems(const VoxelMap& inflated, const MapRecord& record, int count,
                                     uint64_t seed, double min_distance,
                                     const BodyClearance& body) {
  std::vector<Problem> out;
  if (count <= 0 || inflated.cell_count() == 0) return out;
  const std::vector<int32_t> label = free_components(inflated);
  auto label_at = [&](const Eigen::Vector3d& p) -> int32_t {
    if (inflated.blocked(p)) return -1;
    return label[inflated.linear(inflated.to_index(p))];
  };
  // The body must also be inside the map: a start 2 cm above the floor of an obstacle map puts
  // most of a 0.2 m robot under it, and the flown path, which trails the reference by
  // centimetres, leaves the map (a collision) in the first second of flight.
  const Eigen::Vector3d lo = inflated.origin(), hi = inflated.max_corner();
  const double margin = body.obstacles ? std::max(0.0, body.radius) : 0.0;
  const Eigen::Vector3d inner_lo = (lo.array() + margin).matrix();
  const Eigen::Vector3d inner_hi = (hi.array() - margin).matrix();
  auto inside = [&](const Eigen::Vector3d& q) {
    return (q.array() >= inner_lo.array()).all() && (q.array() <= inner_hi.array()).all();
  };
  // Drawn from the box shrunk by the radius (the stream of draws does not depend on the faces'
  // margins), kept only when also each face's margin away from it: uniform in the box shrunk by
  // the larger of the two, and where the margins change nothing the problems are those drawn
  // before they existed.
  FaceMargins keep = body.faces;
  keep.lo = keep.lo.cwiseMax(margin);
  keep.hi = keep.hi.cwiseMax(margin);
  auto fits = [&](const Problem& p) {
    if (!body.obstacles) return true;
    return inside(p.start) && inside(p.goal) && keep.kept_by(inflated, p.start) &&
           keep.kept_by(inflated, p.goal) &&
           point_clearance(*body.obstacles, p.start, body.radius) >= body.radius &&
           point_clearance(*body.obstacles, p.goal, body.radius) >= body.radius;
  };
  if ((inflated.size().array() < keep.lo.array() + keep.hi.array()).any())
    return out;  // the body fits nowhere
  if (record.fixed_problem) {
    const int32_t ls = label_at(record.fixed_problem->start);
    if (ls >= 0 && ls == label_at(record.fixed_problem->goal) && fits(*record.fixed_problem))
      out.push_back(*record.fixed_problem);
  }
  if (static_cast<int>(out.size()) >= count) return out;

  Rng rng(seed);
  const int64_t attempts = int64_t{count} * kProblemAttemptsPerProblem;
  for (int64_t n = 0; n < attempts && static_cast<int>(out.size()) < count; ++n) {
    // Both points are always drawn, so each attempt consumes the same random numbers.
    Problem p{rng.uniform_in_box(inner_lo, inner_hi), rng.uniform_in_box(inner_lo, inner_hi)};
    if ((p.goal - p.start).norm() < min_distance) continue;
    const int32_t ls = label_at(p.start);
    if (ls < 0 || ls != label_at(p.goal) || !fits(p)) continue;
    out.push_back(p);
  }
  return out;
}

}  // namespace mpb

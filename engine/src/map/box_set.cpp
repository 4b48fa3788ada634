#include "mpbench/map/box_set.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

// Overlaps thinner than this (m) do not count: a leaf face lying on a cell face touches, it
// does not cover.
constexpr double kTouch = 1e-9;

Eigen::Matrix2d rotation(double yaw) {
  Eigen::Matrix2d r;
  r << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return r;
}

// One box in the environment frame: its xy rectangle as centre + half sizes along the rotated
// axes, its z interval unchanged (the rotation is about z).
struct PlacedBox {
  Eigen::Vector2d centre, half, u, v;  // u, v: the box's x and y axes in the environment
  double z0, z1;
  Eigen::AlignedBox3d bounds;  // axis-aligned bounds in the environment
};

PlacedBox place(const Eigen::AlignedBox3d& b, const Eigen::Matrix2d& r, const Eigen::Vector3d& t) {
  PlacedBox p;
  p.centre = r * b.center().head<2>() + t.head<2>();
  p.half = b.sizes().head<2>() / 2;
  p.u = r.col(0);
  p.v = r.col(1);
  p.z0 = b.min().z() + t.z();
  p.z1 = b.max().z() + t.z();
  const Eigen::Vector2d reach = (p.u * p.half.x()).cwiseAbs() + (p.v * p.half.y()).cwiseAbs();
  p.bounds.min() << p.centre - reach, p.z0;
  p.bounds.max() << p.centre + reach, p.z1;
  return p;
}

// Separating axes of a rotated rectangle and an axis-aligned square in the plane: the world
// axes are covered by the bounds test, the rectangle's own two remain.
bool overlaps_xy(const PlacedBox& p, const Eigen::Vector2d& lo, double side) {
  const Eigen::Vector2d c = lo + Eigen::Vector2d::Constant(side / 2) - p.centre;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector2d& n = axis == 0 ? p.u : p.v;
    const double cell_reach = side / 2 * (std::abs(n.x()) + std::abs(n.y()));
    if (std::abs(c.dot(n)) >= p.half[axis] + cell_reach - kTouch) return false;
  }
  return true;
}

template <typename Visit>
void for_each_covered_cell(const PlacedBox& p, const VoxelMap& map, Visit visit) {
  const double res = map.resolution();
  const Eigen::Vector3d o = map.origin();
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((p.bounds.min()[a] - o[a] + kTouch) / res)));
    hi[a] = std::min(map.dims()[a] - 1,
                     static_cast<int>(std::ceil((p.bounds.max()[a] - o[a] - kTouch) / res)) - 1);
  }
  const bool axis_aligned = std::abs(p.u.y()) < 1e-12;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        if (!axis_aligned &&
            !overlaps_xy(p, Eigen::Vector2d(o.x() + i * res, o.y() + j * res), res))
          continue;
        visit(Eigen::Vector3i(i, j, k));
      }
}

}  // namespace

BoxSet BoxSet::moved(double more_yaw, const Eigen::Vector3d& more_translation) const {
  BoxSet out = *this;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r.topLeftCorner<2, 2>() = rotation(more_yaw);
  out.yaw = yaw + more_yaw;
  out.translation = r * translation + more_translation;
  return out;
}

BoxSet boxes_within(const BoxSet& set, const Eigen::AlignedBox3d& box) {
  BoxSet out;
  out.unknown_is_occupied = set.unknown_is_occupied;
  out.yaw = set.yaw;
  out.translation = set.translation;
  const Eigen::Matrix2d r = rotation(set.yaw);
  auto keep = [&](const std::vector<Eigen::AlignedBox3d>& from,
                  std::vector<Eigen::AlignedBox3d>& to) {
    for (const auto& b : from)
      if (place(b, r, set.translation).bounds.intersects(box)) to.push_back(b);
  };
  keep(set.occupied, out.occupied);
  if (set.unknown_is_occupied) keep(set.known_free, out.known_free);
  return out;
}

VoxelMap rasterize_boxes(const BoxSet& set, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& size, double resolution) {
  VoxelMap map = VoxelMap::covering(origin, size, resolution);
  const Eigen::Matrix2d r = rotation(set.yaw);
  for (const auto& b : set.occupied)
    for_each_covered_cell(place(b, r, set.translation), map,
                          [&](const Eigen::Vector3i& c) { map.set_occupied(c); });
  if (set.unknown_is_occupied) {
    std::vector<uint8_t> known(map.cell_count(), 0);
    for (const auto* list : {&set.occupied, &set.known_free})
      for (const auto& b : *list)
        for_each_covered_cell(place(b, r, set.translation), map,
                              [&](const Eigen::Vector3i& c) { known[map.linear(c)] = 1; });
    for (size_t k = 0; k < known.size(); ++k)
      if (!known[k]) map.set_occupied(k);
  }
  return map;
}

}  // namespace mpb

#include "mpbench/frontend/state_box.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

// Whether one axis of the motion stays in [lo, hi] over [0, T].
bool axis_inside(double p0, double v0, double a0, double j, double T, double lo, double hi) {
  auto inside = [&](double t) {
    const double p = p0 + t * (v0 + t * (a0 / 2 + t * j / 6));
    return p >= lo && p <= hi;
  };
  if (!inside(0) || !inside(T)) return false;
  // Turning points: roots of v(t) = v0 + a0 t + j t^2 / 2 strictly inside (0, T).
  auto turning_inside = [&](double t) { return !(t > 0 && t < T) || inside(t); };
  if (j == 0) return a0 == 0 || turning_inside(-v0 / a0);
  const double disc = a0 * a0 - 2 * j * v0;
  if (disc < 0) return true;  // v keeps its sign: p is monotone
  const double s = std::sqrt(disc);
  // The numerically stable pair: q = -(a0 + sign(a0) s), roots q / j and 2 v0 / q.
  const double q = -(a0 + std::copysign(s, a0));
  if (!turning_inside(q / j)) return false;
  return q == 0 || turning_inside(2 * v0 / q);
}

}  // namespace

bool StateBox::contains_motion(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                               const Eigen::Vector3d& a0, const Eigen::Vector3d& j,
                               double T) const {
  for (int i = 0; i < 3; ++i)
    if (!axis_inside(p0[i], v0[i], a0[i], j[i], T, lo[i], hi[i])) return false;
  return true;
}

StateBox kinodynamic_state_box(const VoxelMap& map, double face_margin, const Problem& problem) {
  StateBox box{map.origin(), map.max_corner()};
  box.lo.x() += face_margin;
  box.lo.y() += face_margin;  // the floor (lo.z) keeps its own rule: no margin
  box.hi.array() -= face_margin;
  box.lo = box.lo.cwiseMin(problem.start).cwiseMin(problem.goal);
  box.hi = box.hi.cwiseMax(problem.start).cwiseMax(problem.goal);
  return box;
}

ParamSpec face_margin_param() {
  return {"face_margin",
          0.05,
          0.0,
          1.0,
          "m; states keep this far inside the map's side faces and ceiling (room for the "
          "tracking error; the floor has its own rule; yields to start and goal; MPL and "
          "Dispersion cross it only when no route is left inside it)",
          false,
          {}};
}

}  // namespace mpb

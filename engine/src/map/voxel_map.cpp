#include "mpbench/map/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mpbench/map/distance_transform.hpp"

namespace mpb {

VoxelMap::VoxelMap(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& dims)
    : origin_(origin), resolution_(resolution), dims_(dims) {
  if (!(resolution > 0) || !std::isfinite(resolution) || (dims.array() < 0).any())
    throw std::invalid_argument("VoxelMap: resolution must be positive and dims non-negative");
  // The last line of defence: callers admit their grids against AdmissionLimits before they get
  // here (core/limits.hpp), so this only stops a caller that forgot, before it allocates.
  const uint64_t cells = grid_cells(dims);
  if (cells > kMaxVoxelMapCells)
    throw std::length_error("VoxelMap: " + std::to_string(cells) + " cells is more than any grid " +
                            "may hold (2^32)");
  occupancy_.assign(static_cast<size_t>(cells), 0);
}

VoxelMap VoxelMap::covering(const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                            double resolution) {
  auto dims = grid_dims(size, resolution);
  if (!dims) throw std::length_error("VoxelMap: " + dims.error().message);
  return VoxelMap(origin, resolution, *dims);
}

size_t VoxelMap::occupied_count() const {
  return static_cast<size_t>(
      std::count_if(occupancy_.begin(), occupancy_.end(), [](uint8_t c) { return c != 0; }));
}

bool VoxelMap::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d hi = max_corner();
  return (p.array() >= origin_.array()).all() && (p.array() < hi.array()).all();
}

Eigen::Vector3i VoxelMap::to_index(const Eigen::Vector3d& p) const {
  // Clamped before the conversion, which is undefined for values an int cannot hold: a point far
  // outside (or NaN) still maps to an index outside the grid, never to a wrapped one inside it.
  constexpr double kFar = 1 << 30;
  Eigen::Vector3i i;
  for (int a = 0; a < 3; ++a) {
    const double v = std::floor((p[a] - origin_[a]) / resolution_);
    i[a] = static_cast<int>(v > -kFar ? (v < kFar ? v : kFar) : -kFar);
  }
  return i;
}

Eigen::Vector3i VoxelMap::unlinear(size_t k) const {
  const size_t nx = static_cast<size_t>(dims_.x()), ny = static_cast<size_t>(dims_.y());
  return {static_cast<int>(k % nx), static_cast<int>((k / nx) % ny),
          static_cast<int>(k / (nx * ny))};
}

bool VoxelMap::blocked(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return true;
  const Eigen::Vector3i i = to_index(p);
  return !in_bounds(i) || occupied(i);
}

bool VoxelMap::segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (blocked(a) || blocked(b)) return false;
  Eigen::Vector3i cell = to_index(a);
  const Eigen::Vector3i last = to_index(b);
  const Eigen::Vector3d dir = b - a;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (dir[k] > 0) {
      step[k] = 1;
      t_max[k] = (origin_[k] + (cell[k] + 1) * resolution_ - a[k]) / dir[k];
      t_delta[k] = resolution_ / dir[k];
    } else if (dir[k] < 0) {
      step[k] = -1;
      t_max[k] = (origin_[k] + cell[k] * resolution_ - a[k]) / dir[k];
      t_delta[k] = -resolution_ / dir[k];
    } else {
      step[k] = 0;
      t_max[k] = kInf;
      t_delta[k] = kInf;
    }
  }
  // Walk cell by cell; the number of steps is bounded by the Manhattan distance in cells.
  const int max_steps = (last - cell).cwiseAbs().sum() + 3;
  for (int n = 0; n < max_steps && cell != last; ++n) {
    int k = 0;
    if (t_max[1] < t_max[k]) k = 1;
    if (t_max[2] < t_max[k]) k = 2;
    if (t_max[k] > 1.0) break;
    cell[k] += step[k];
    t_max[k] += t_delta[k];
    if (!in_bounds(cell) || occupied(cell)) return false;
  }
  return true;
}

namespace {

// Inflation by a small radius (a few cells, the usual case: 0.3 m at 0.1 m) without a full
// distance transform: the squared distance to the nearest occupied centre is
// min over offsets (i, j, k) of i^2 + j^2 + k^2, so it separates into a per-row distance along
// x (two sweeps), then windowed minima over |j|, |k| <= floor(r) along y and z. Each window
// step is one contiguous pass over a row or plane, which the compiler vectorises. Exact: any
// offset beyond floor(r) on one axis is already farther than r.
std::vector<uint8_t> inflate_small(const std::vector<uint8_t>& occ, const Eigen::Vector3i& dims,
                                   int reach, double limit) {
  using D2 = uint16_t;  // squared distances in cells stay below 3 (reach + 1)^2 <= 507
  const size_t nx = static_cast<size_t>(dims.x()), ny = static_cast<size_t>(dims.y()),
               nz = static_cast<size_t>(dims.z());
  const size_t plane = nx * ny;
  const int far = reach + 1;  // "no occupied cell within reach along x"
  const D2 cut = static_cast<D2>(std::floor(limit));
  // out[i] = min(out[i], in[i] + add): one contiguous, vectorisable pass.
  auto relax = [](D2* __restrict out, const D2* __restrict in, size_t n, D2 add) {
    for (size_t i = 0; i < n; ++i) {
      const D2 v = static_cast<D2>(in[i] + add);
      out[i] = v < out[i] ? v : out[i];
    }
  };
  // Planes are processed as a rolling window of 2 reach + 1 planes of the y-pass result, so the
  // working set stays in cache and no grid-sized temporaries are allocated (page faults on fresh
  // multi-megabyte buffers cost more than the arithmetic here).
  const size_t window = static_cast<size_t>(2 * reach + 1);
  std::vector<D2> gx(plane), ring(window * plane), d2(plane);
  std::vector<uint8_t> result(occ.size());
  for (size_t z = 0; z < nz + static_cast<size_t>(reach); ++z) {
    if (z < nz) {
      // 1) squared distance along x to the nearest occupied cell of the same row, capped.
      for (size_t y = 0; y < ny; ++y) {
        const uint8_t* o = occ.data() + z * plane + y * nx;
        D2* g = gx.data() + y * nx;
        int d = far;
        for (size_t x = 0; x < nx; ++x) {
          d = o[x] ? 0 : std::min(d + 1, far);
          g[x] = static_cast<D2>(d);
        }
        d = far;
        for (size_t x = nx; x-- > 0;) {
          d = o[x] ? 0 : std::min(d + 1, far);
          g[x] = static_cast<D2>(std::min<int>(g[x], d));
        }
        for (size_t x = 0; x < nx; ++x) g[x] = static_cast<D2>(g[x] * g[x]);
      }
      // 2) along y: gy = min_j j^2 + gx(y + j), into the ring slot of plane z.
      D2* gy = ring.data() + (z % window) * plane;
      std::copy(gx.begin(), gx.end(), gy);
      for (size_t y = 0; y < ny; ++y)
        for (int j = 1; j <= reach; ++j) {
          const D2 jj = static_cast<D2>(j * j);
          if (y + j < ny) relax(gy + y * nx, gx.data() + (y + j) * nx, nx, jj);
          if (y >= static_cast<size_t>(j)) relax(gy + y * nx, gx.data() + (y - j) * nx, nx, jj);
        }
    }
    if (z < static_cast<size_t>(reach)) continue;
    // 3) along z for plane zo, whose neighbours zo - reach .. zo + reach are all in the ring.
    const size_t zo = z - static_cast<size_t>(reach);
    std::copy_n(ring.data() + (zo % window) * plane, plane, d2.data());
    for (int k = 1; k <= reach; ++k) {
      const D2 kk = static_cast<D2>(k * k);
      if (zo + k < nz) relax(d2.data(), ring.data() + ((zo + k) % window) * plane, plane, kk);
      if (zo >= static_cast<size_t>(k))
        relax(d2.data(), ring.data() + ((zo - k) % window) * plane, plane, kk);
    }
    uint8_t* out = result.data() + zo * plane;
    for (size_t c = 0; c < plane; ++c) out[c] = d2[c] <= cut ? 1 : 0;
  }
  return result;
}

// Above this reach (in cells) the windowed passes cost more than the O(cells) exact EDT.
constexpr int kMaxWindowReach = 12;  // keeps 3 (reach + 1)^2 inside uint16_t

}  // namespace

VoxelMap VoxelMap::inflated(double radius) const {
  // Nothing to grow from (the transform would be +inf everywhere, which an infinite radius --
  // a radius of 1e299 cells -- would otherwise count as "within").
  if (!(radius > 0) ||
      std::none_of(occupancy_.begin(), occupancy_.end(), [](uint8_t c) { return c != 0; }))
    return *this;
  const double r_cells = radius / resolution_;
  const double limit = r_cells * r_cells * (1 + 1e-12);
  const double reach_cells = std::floor(std::sqrt(limit));  // may be huge: compared as a double
  if (reach_cells <= kMaxWindowReach) {
    const int reach = static_cast<int>(reach_cells);
    VoxelMap out;  // everything but the occupancy, which is computed rather than copied
    out.origin_ = origin_;
    out.resolution_ = resolution_;
    out.dims_ = dims_;
    out.record = record;
    out.occupancy_ = inflate_small(occupancy_, dims_, reach, limit);
    return out;
  }
  VoxelMap out = *this;
  const std::vector<double> d2 = squared_distance_transform(occupancy_, dims_);
  for (size_t k = 0; k < d2.size(); ++k)
    if (d2[k] <= limit) out.occupancy_[k] = 1;
  return out;
}

}  // namespace mpb

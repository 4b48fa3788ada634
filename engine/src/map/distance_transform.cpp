#include "mpbench/map/distance_transform.hpp"

#include <algorithm>
#include <limits>

namespace mpb {

void distance_transform_1d(const double* f, int n, double* d, int* v, double* z) {
  // Lower envelope of the parabolas (q - p)^2 + f(p); v holds their apexes, z the boundaries.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;  // an infinite parabola is never on the envelope
    double s = 0;
    while (k >= 0) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
  }
}

std::vector<double> squared_distance_transform(const std::vector<uint8_t>& seeds,
                                               const Eigen::Vector3i& dims) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  std::vector<double> grid(seeds.size());
  if (seeds.empty()) return grid;
  // First axis: with 0/1 seeds the 1-D transform is the squared distance to the nearest seed of
  // the row, which two sweeps find without building the envelope or gathering a line.
  for (size_t row = 0; row < static_cast<size_t>(ny) * nz; ++row) {
    const uint8_t* s = seeds.data() + row * nx;
    double* g = grid.data() + row * nx;
    int last = -1;  // the nearest seed at or before i
    for (int i = 0; i < nx; ++i) {
      if (s[i]) last = i;
      g[i] = last < 0 ? kInf : double(i - last) * (i - last);
    }
    last = -1;  // the nearest seed at or after i
    for (int i = nx - 1; i >= 0; --i) {
      if (s[i]) last = i;
      if (last >= 0) g[i] = std::min(g[i], double(last - i) * (last - i));
    }
  }

  const int n_max = std::max({nx, ny, nz});
  std::vector<double> f(n_max), d(n_max), z(n_max + 1);
  std::vector<int> v(n_max);
  // The other axes: gather a line, transform it, scatter it back.
  auto pass = [&](int n, size_t stride, auto&& line_starts) {
    line_starts([&](size_t base) {
      for (int i = 0; i < n; ++i) f[i] = grid[base + i * stride];
      distance_transform_1d(f.data(), n, d.data(), v.data(), z.data());
      for (int i = 0; i < n; ++i) grid[base + i * stride] = d[i];
    });
  };
  const size_t sx = 1, sy = static_cast<size_t>(nx), sz = static_cast<size_t>(nx) * ny;
  pass(ny, sy, [&](auto&& run) {
    for (int zi = 0; zi < nz; ++zi)
      for (int xi = 0; xi < nx; ++xi) run(xi * sx + zi * sz);
  });
  pass(nz, sz, [&](auto&& run) {
    for (int yi = 0; yi < ny; ++yi)
      for (int xi = 0; xi < nx; ++xi) run(xi * sx + yi * sy);
  });
  return grid;
}

}  // namespace mpb

#include "mpbench/sim/spatial_sampling.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

// d^m/ds^m of one piece at s (Horner on the m-th derivative's coefficients).
Eigen::Vector3d piece_derivative(const Trajectory::Coefficients& c, double s, int m) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = static_cast<int>(c.cols()) - 1; k >= m; --k) {
    double factor = 1;
    for (int r = 0; r < m; ++r) factor *= (k - r);
    out = out * s + factor * c.col(k);
  }
  return out;
}

}  // namespace

std::vector<double> spatial_sample_times(const Trajectory& traj, double max_step_m) {
  std::vector<double> times;
  if (traj.empty() || !(max_step_m > 0)) return times;
  double t0 = 0;
  for (int i = 0; i < traj.pieces(); ++i) {
    const Trajectory::Coefficients& c = traj.piece_coefficients(i);
    const double T = traj.piece_duration(i);
    const int degree = static_cast<int>(c.cols()) - 1;
    std::vector<double> norms(static_cast<size_t>(std::max(degree, 0)) + 1, 0.0);
    // Upper bound of the path length over [s, s + h]: g(h) = h B(h) = sum_m norms[m] h^m.
    auto length_bound = [&](double h) {
      double b = 0;
      for (int m = degree; m >= 1; --m) b = b * h + norms[m];
      return b * h;
    };
    auto length_bound_slope = [&](double h) {
      double b = 0;
      for (int m = degree; m >= 1; --m) b = b * h + m * norms[m];
      return b;
    };
    double s = 0;
    while (true) {
      if (i == 0 || s > 0) times.push_back(t0 + s);  // a piece's start is the last one's end
      if (s >= T) break;
      double fact = 1;  // (m - 1)!
      for (int m = 1; m <= degree; ++m) {
        if (m > 1) fact *= (m - 1);
        norms[m] = piece_derivative(c, s, m).norm() / fact;
      }
      // The longest h with g(h) <= max_step: g is a polynomial with non-negative coefficients,
      // so increasing and convex on h >= 0. Each term alone bounds the root from above, and
      // Newton's method from above stays above it and converges; a last shrink makes it feasible.
      double h = T - s;
      if (length_bound(h) > max_step_m) {
        for (int m = 1; m <= degree; ++m)
          if (norms[m] > 0) h = std::min(h, std::pow(max_step_m / norms[m], 1.0 / m));
        for (int it = 0; it < 50; ++it) {
          const double excess = length_bound(h) - max_step_m;
          if (excess <= 1e-12 * max_step_m) break;
          const double next = h - excess / length_bound_slope(h);
          if (!(next < h)) break;
          h = next;
        }
        for (double f = 1e-9; length_bound(h) > max_step_m; f *= 2) h *= 1 - std::min(f, 0.5);
      }
      // (A step too small to advance s would mean a speed near 1e300: move by one ulp.)
      s = T - s <= h ? T : std::max(s + h, std::nextafter(s, T));
    }
    t0 += T;
  }
  times.back() = traj.duration();  // the sum of piece durations, to the last bit
  return times;
}

}  // namespace mpb

#include "mpbench/backend/altro_trajectory.hpp"

namespace mpb {
namespace {

// Septic on s in [0, 1] with position, velocity, acceleration and jerk (times T^n) given at both
// ends; the first four coefficients come from s = 0, the last four from the residuals at s = 1
// through the inverse of the end-condition matrix [[1 1 1 1], [4 5 6 7], [12 20 30 42],
// [24 60 120 210]]. Returned in real time (column i multiplies t^i).
Trajectory::Coefficients septic_hermite(double T, const Eigen::Matrix<double, 3, 4>& start,
                                        const Eigen::Matrix<double, 3, 4>& end) {
  const double T2 = T * T, T3 = T2 * T;
  Eigen::Matrix<double, 3, 8> c;
  c.col(0) = start.col(0);
  c.col(1) = start.col(1) * T;
  c.col(2) = start.col(2) * T2 / 2;
  c.col(3) = start.col(3) * T3 / 6;
  const Eigen::Vector3d r0 = end.col(0) - (c.col(0) + c.col(1) + c.col(2) + c.col(3));
  const Eigen::Vector3d r1 = end.col(1) * T - (c.col(1) + 2 * c.col(2) + 3 * c.col(3));
  const Eigen::Vector3d r2 = end.col(2) * T2 - (2 * c.col(2) + 6 * c.col(3));
  const Eigen::Vector3d r3 = end.col(3) * T3 - 6 * c.col(3);
  c.col(4) = 35 * r0 - 15 * r1 + 2.5 * r2 - r3 / 6;
  c.col(5) = -84 * r0 + 39 * r1 - 7 * r2 + 0.5 * r3;
  c.col(6) = 70 * r0 - 34 * r1 + 6.5 * r2 - 0.5 * r3;
  c.col(7) = -20 * r0 + 10 * r1 - 2 * r2 + r3 / 6;
  Trajectory::Coefficients out(3, 8);
  double scale = 1;
  for (int i = 0; i < 8; ++i, scale /= T) out.col(i) = c.col(i) * scale;
  return out;
}

}  // namespace

Trajectory altro_trajectory(const AltroDynamics& dynamics, const std::vector<AltroState>& X,
                            const std::vector<Eigen::Vector4d>& U) {
  Trajectory out;
  auto ends = [&](const AltroState& x, const Eigen::Vector4d& rate) {
    Eigen::Matrix<double, 3, 4> e;
    e << x.body.p, x.body.v, dynamics.acceleration(x), dynamics.jerk(x, rate);
    return e;
  };
  for (size_t k = 0; k + 1 < X.size() && k < U.size(); ++k)
    out.add_piece(dynamics.dt(),
                  septic_hermite(dynamics.dt(), ends(X[k], U[k]), ends(X[k + 1], U[k])));
  return out;
}

}  // namespace mpb

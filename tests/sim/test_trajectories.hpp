#pragma once
// Reference trajectories with known closed forms, shared by the simulator and metrics tests.
#include <cmath>
#include <vector>

#include "mpbench/trajectory/trajectory.hpp"

namespace mpb::testing_traj {

// p(t) = p0 + L dir (10 s^3 - 15 s^4 + 6 s^5), s = t / T: rest to rest, one piece.
inline Trajectory rest_to_rest_quintic(const Eigen::Vector3d& p0, const Eigen::Vector3d& dir,
                                       double L, double T) {
  Trajectory::Coefficients c = Trajectory::Coefficients::Zero(3, 6);
  c.col(0) = p0;
  c.col(3) = dir * (10 * L / std::pow(T, 3));
  c.col(4) = dir * (-15 * L / std::pow(T, 4));
  c.col(5) = dir * (6 * L / std::pow(T, 5));
  Trajectory t;
  t.add_piece(T, c);
  return t;
}

inline Trajectory constant_position(const Eigen::Vector3d& p, double T) {
  Trajectory::Coefficients c = Trajectory::Coefficients::Zero(3, 6);
  c.col(0) = p;
  Trajectory t;
  t.add_piece(T, c);
  return t;
}

// Horizontal circle of radius r about `centre` at angular rate w for `turns` turns, as quintic
// Hermite pieces through exact knots every h seconds (interpolation error ~ r (w h)^6 / 6!).
inline Trajectory circle(const Eigen::Vector3d& centre, double r, double w, double turns,
                         double h = 0.05) {
  const double T = turns * 2 * M_PI / w;
  const int n = static_cast<int>(std::ceil(T / h));
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p, v, a;
  for (int k = 0; k <= n; ++k) {
    const double tk = T * k / n, c = std::cos(w * tk), s = std::sin(w * tk);
    t.push_back(tk);
    p.push_back(centre + r * Eigen::Vector3d(c, s, 0));
    v.push_back(r * w * Eigen::Vector3d(-s, c, 0));
    a.push_back(-r * w * w * Eigen::Vector3d(c, s, 0));
  }
  return Trajectory::from_knots(t, p, v, a);
}

}  // namespace mpb::testing_traj

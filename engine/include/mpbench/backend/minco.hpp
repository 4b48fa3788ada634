#pragma once
// MINCO, s = 3 (Wang et al. 2022, IEEE T-RO, "Geometrically Constrained Trajectory Optimization
// for Multicopters", Thm. 2 and section IV-B): the minimum-jerk piecewise quintic through given
// waypoints q with given durations T is the unique solution of one banded linear system
// A(T) c = b(q), so the map (q, T) -> c is smooth and any cost of c has gradients with respect
// to q and T by one adjoint solve with A^T (their eq. (55)-(58)).
#include <vector>

#include <Eigen/Core>

#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

// A square banded matrix with p sub- and q super-diagonals, LU-factorised in place without
// pivoting: O(n p q), and MINCO's row order below keeps every pivot nonzero.
class BandedSystem {
 public:
  void create(int n, int lower, int upper);  // allocates, zero-filled
  void set_zero();
  double& operator()(int i, int j) { return data_[i * width_ + (j - i + lower_)]; }
  double operator()(int i, int j) const { return data_[i * width_ + (j - i + lower_)]; }
  void factorize();
  // In place: b <- A^{-1} b, and b <- A^{-T} b (the adjoint solve).
  void solve(Eigen::MatrixX3d& b) const;
  void solve_adjoint(Eigen::MatrixX3d& b) const;

 private:
  int n_ = 0, lower_ = 0, upper_ = 0, width_ = 0;
  std::vector<double> data_;
};

class MinJerkSpline {
 public:
  // Columns of head/tail: position, velocity, acceleration. Allocates for `pieces` pieces.
  void reset(const Eigen::Matrix3d& head_pva, const Eigen::Matrix3d& tail_pva, int pieces);
  // q: 3 x (pieces - 1) interior waypoints; T: pieces positive durations. No allocation.
  void update(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T);

  int pieces() const { return pieces_; }
  // Row 6 i + k holds c_{i,k}^T, the coefficient of s^k on piece i.
  const Eigen::MatrixX3d& coefficients() const { return c_; }
  const Eigen::VectorXd& durations() const { return T1_; }
  // Sum over pieces of the integral of ||jerk||^2.
  double energy() const;
  // Adds dE/dc and the explicit dE/dT (c held fixed).
  void add_energy_gradient(Eigen::MatrixX3d& dK_dc, Eigen::VectorXd& dK_dT) const;
  // From the partial derivatives of a cost K(c, T) to its total derivatives with respect to q
  // and T, with c = c(q, T). `dK_dc` is overwritten (it becomes the adjoint); `dK_dT` gains the
  // implicit part. No allocation.
  void propagate_gradient(Eigen::MatrixX3d& dK_dc, Eigen::VectorXd& dK_dT,
                          Eigen::Matrix3Xd& dK_dq) const;

  Trajectory trajectory() const;

 private:
  int pieces_ = 0;
  Eigen::Matrix3d head_, tail_;
  BandedSystem A_;
  Eigen::MatrixX3d b_, c_;
  Eigen::VectorXd T1_, T2_, T3_, T4_, T5_;  // cached powers of the durations
};

}  // namespace mpb

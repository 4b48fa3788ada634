#pragma once
// The ALTRO back-end's discrete dynamics: the shared quadrotor model (dynamics/quadrotor.hpp)
// stepped by rk4_step at the fixed knot spacing, with analytic Jacobians of that very step in
// the 12-D error state (dp, phi, dv, dw), phi the Rodrigues parameters of the attitude error.
#include <Eigen/Core>

#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

constexpr int kAltroErrorDim = 12;
constexpr int kAltroInputDim = 4;
using AltroError = Eigen::Matrix<double, kAltroErrorDim, 1>;
using AltroStateMatrix = Eigen::Matrix<double, kAltroErrorDim, kAltroErrorDim>;
using AltroInputMatrix = Eigen::Matrix<double, kAltroErrorDim, kAltroInputDim>;

// x (-) x_ref and x_ref (+) dx: the error state and its retraction (inverse of each other).
AltroError state_error(const QuadrotorState& x, const QuadrotorState& x_ref);
QuadrotorState state_retract(const QuadrotorState& x_ref, const AltroError& dx);

class AltroDynamics {
 public:
  AltroDynamics(const QuadrotorParams& params, double dt) : params_(params), dt_(dt) {}

  double dt() const { return dt_; }
  const QuadrotorParams& params() const { return params_; }

  QuadrotorState step(const QuadrotorState& x, const Eigen::Vector4d& thrusts) const {
    return rk4_step(params_, x, thrusts, dt_);
  }
  // dx_next = A dx + B du to first order, with dx, dx_next error states about x and step(x, u).
  void jacobians(const QuadrotorState& x, const Eigen::Vector4d& thrusts, AltroStateMatrix& A,
                 AltroInputMatrix& B) const;

 private:
  QuadrotorParams params_;
  double dt_;
};

}  // namespace mpb

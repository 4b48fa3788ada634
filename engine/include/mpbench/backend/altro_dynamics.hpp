#pragma once
// The ALTRO back-end's discrete dynamics. The state is the rigid-body quadrotor of
// dynamics/quadrotor.hpp augmented with its four rotor thrusts; the input is their rate of
// change, held constant over a knot interval, so thrust is continuous and piecewise linear in
// time. A thrust-rate input is what makes the solution smooth: piecewise-constant thrusts jump at
// every knot, and with them the acceleration (infinite jerk). One interval is `substeps` classical
// RK4 steps of the shared rigid-body model with the thrust ramp f(t) = f_k + t u_k evaluated
// exactly at every stage, the quaternion renormalised after each. Substeps matter for the output:
// position lies five integrations away from a thrust rate (rate -> torque -> body rate ->
// attitude -> acceleration -> velocity -> position), so one RK4 step of 0.1 s misplaces a knot by
// ~20 um against the continuous flight, and an interpolant through knots that far off the flight
// has metres per second cubed of spurious jerk; four substeps bring it to ~0.1 um (tested). The
// Jacobians are of that very map, in the 16-D error state (dp, phi, dv, dw, df), phi the
// Rodrigues parameters of the attitude error.
#include <Eigen/Core>

#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

constexpr int kAltroBodyErrorDim = 12;  // dp, phi, dv, dw
constexpr int kAltroErrorDim = 16;      // ... and df, the rotor thrusts
constexpr int kAltroInputDim = 4;       // rotor thrust rates (N/s)
using AltroError = Eigen::Matrix<double, kAltroErrorDim, 1>;
using AltroStateMatrix = Eigen::Matrix<double, kAltroErrorDim, kAltroErrorDim>;
using AltroInputMatrix = Eigen::Matrix<double, kAltroErrorDim, kAltroInputDim>;

struct AltroState {
  QuadrotorState body;
  Eigen::Vector4d thrust = Eigen::Vector4d::Zero();  // N per rotor, at this knot
};

// x (-) x_ref and x_ref (+) dx: the error state and its retraction (inverse of each other).
AltroError state_error(const AltroState& x, const AltroState& x_ref);
AltroState state_retract(const AltroState& x_ref, const AltroError& dx);

class AltroDynamics {
 public:
  AltroDynamics(const QuadrotorParams& params, double dt, int substeps = 1)
      : params_(params), dt_(dt), substeps_(substeps) {}

  double dt() const { return dt_; }
  int substeps() const { return substeps_; }
  const QuadrotorParams& params() const { return params_; }

  // One interval of length dt with thrust rates `rate` (N/s per rotor).
  AltroState step(const AltroState& x, const Eigen::Vector4d& rate) const;
  // dx_next = A dx + B du to first order, with dx, dx_next error states about x and step(x, u).
  void jacobians(const AltroState& x, const Eigen::Vector4d& rate, AltroStateMatrix& A,
                 AltroInputMatrix& B) const;

  // World acceleration and jerk of the body at state x while the thrusts change at `rate`:
  // a = R(q) e3 F / m - g e3 and j = R(q) (w x e3 F + e3 dF/dt) / m, F the collective thrust.
  Eigen::Vector3d acceleration(const AltroState& x) const;
  Eigen::Vector3d jerk(const AltroState& x, const Eigen::Vector4d& rate) const;

 private:
  QuadrotorParams params_;
  double dt_;
  int substeps_;
};

}  // namespace mpb

#pragma once
// ALTRO's initial guess. For a reference with velocities (a kinodynamic plan, retimed) the solve
// starts from the plan itself rather than from hover: the reference's flat states at every knot
// (differential flatness, Mellinger and Kumar 2011: thrust, attitude and body rates from the
// acceleration and jerk along the path) tracked from the start state by time-varying LQR on the
// very discrete dynamics the solver uses, so the guess is a dynamically consistent rollout that
// follows the plan. Without velocities (geometric paths) the guess stays the hover rollout.
#include <vector>

#include <Eigen/Core>

#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/backend/altro_reference.hpp"

namespace mpb {

// The reference's flat states and their thrust rates, one state per knot. Acceleration and jerk
// are central differences of the reference velocities (zero at both ends: the vehicle starts and
// ends hovering); collective thrust m |a + g e3|; body z along a + g e3 at zero yaw; body rates
// from the jerk, w = (-h . y_b, h . x_b, 0) with h = m / F (j - (z_b . j) z_b); rotor thrusts
// from the collective thrust and the torques J w' + w x J w (the mixer's inverse), clamped to
// [thrust_min, thrust_max]; thrust rates the differences of consecutive rotor thrusts over dt.
void flat_reference(const AltroReference& reference, const QuadrotorParams& params,
                    double thrust_min, double thrust_max, std::vector<AltroState>& X,
                    std::vector<Eigen::Vector4d>& U);

// The rollout from X[0] (given) that tracks (X_ref, U_ref) with the time-varying LQR of the
// discrete dynamics linearised about the reference (Riccati on the 16-D error state):
// u_k = U_ref_k - K_k (x_k (-) X_ref_k), each thrust rate clipped so the rotor thrusts stay in
// [thrust_min, thrust_max]. Fills X[1..] and U.
void tracked_rollout(const AltroDynamics& dynamics, const std::vector<AltroState>& X_ref,
                     const std::vector<Eigen::Vector4d>& U_ref, double thrust_min,
                     double thrust_max, std::vector<AltroState>& X,
                     std::vector<Eigen::Vector4d>& U);

}  // namespace mpb

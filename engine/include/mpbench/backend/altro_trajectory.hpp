#pragma once
// The Trajectory of an ALTRO solution: what the vehicle flies between the knots, not a smoothing
// of them. Within an interval the thrusts ramp linearly and the body follows the rigid-body
// dynamics, so position is smooth there; each interval becomes one septic (degree 7) Hermite
// piece matching the dynamics' position, velocity, acceleration and jerk at both of its ends
// (AltroDynamics::acceleration and ::jerk, with that interval's thrust rates). Position,
// velocity and acceleration are continuous across knots; jerk jumps where the thrust rate does,
// as the vehicle's does. Interpolation error within a 0.1 s interval is of order dt^8 times the
// eighth derivative (micrometres; tested against a fine integration of the same dynamics).
#include <vector>

#include <Eigen/Core>

#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

// X has one state per knot, U one thrust rate per interval (X.size() - 1 of them, >= 1).
Trajectory altro_trajectory(const AltroDynamics& dynamics, const std::vector<AltroState>& X,
                            const std::vector<Eigen::Vector4d>& U);

}  // namespace mpb

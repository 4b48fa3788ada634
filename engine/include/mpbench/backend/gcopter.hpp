#pragma once
// GCOPTER back-end (Wang et al. 2022, IEEE T-RO, "Geometrically Constrained Trajectory
// Optimization for Multicopters"): a MINCO minimum-jerk trajectory through the corridor, one
// piece per polytope, with interior waypoints and piece durations as the decision variables.
// Durations are T = T(tau), a smooth positive diffeomorphism (their eq. (65)), so the problem is
// unconstrained; the corridor, the speed bound and the thrust bound (by flatness) enter as
// smoothed exact penalties integrated by the trapezoid rule over samples of each piece, and the
// time weight rho trades duration against jerk. Solved with L-BFGS (LBFGSpp, backtracking line
// search on the weak Wolfe conditions, like GCOPTER's Lewis-Overton search). Penalties are soft, so
// the result is always checked afterwards.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "mpbench/backend/backend.hpp"
#include "mpbench/backend/flatness.hpp"
#include "mpbench/backend/minco.hpp"
#include "mpbench/core/params.hpp"

namespace mpb {

struct GcopterOptions {
  double rho = 16.0;              // time weight: cost per second of duration
  double weight_corridor = 1e4;   // per m of corridor violation, per s
  double weight_waypoint = 1e4;   // per m of a waypoint outside either of its two polytopes
  double weight_speed = 1e4;      // per (m/s)^2 of v^2 - v_max^2, per s
  double weight_thrust = 1e4;     // per N^2 of thrust outside [t_min, t_max] (squared form), per s
  double smoothing = 1e-2;        // width of the C2 smoothing of the exact (L1) penalties
  double corridor_margin = 0.02;  // m; the penalty pushes samples this far inside each polytope
  int samples_per_piece = 16;     // trapezoid intervals per piece
  int max_iterations = 1000;      // L-BFGS iteration cap (the only limit: deterministic)
  int memory = 8;                 // L-BFGS history
  double relative_cost_tolerance = 1e-4;  // stop when |f_{k-3} - f_k| <= this * max(1, |f|)
  bool optimize_time = true;              // false: durations stay at the initial allocation
  // Feasibility after the solve, checked on `check_samples_per_piece` samples per piece:
  double corridor_tolerance = 0.01;  // m outside the piece's polytope
  double limit_tolerance = 0.01;     // relative excess of speed and thrust (1 %)
  int check_samples_per_piece = 64;

  std::optional<std::string> invalid() const;
};

// The bound-penalised MINCO objective of one problem, for the solver and for tests.
class GcopterProblem {
 public:
  // Allocates everything the cost needs. Fails with a reason on an unusable corridor.
  std::optional<std::string> setup(const Corridor& corridor, const RobotLimits& limits,
                                   const GcopterOptions& options);
  int dimension() const { return static_cast<int>(x0_.size()); }
  int pieces() const { return pieces_; }
  const Eigen::VectorXd& initial_guess() const { return x0_; }
  // s; the durations the solve starts from (and keeps when optimize_time is off).
  const Eigen::VectorXd& initial_durations() const { return fixed_T_; }
  // The objective and its analytic gradient. No allocation.
  double cost(const Eigen::VectorXd& x, Eigen::VectorXd& gradient);
  // The trajectory for decision vector x.
  Trajectory trajectory(const Eigen::VectorXd& x);

  struct Check {
    double corridor = 0;    // m, largest excursion outside the piece's own polytope
    double max_speed = 0;   // m/s
    double max_thrust = 0;  // N
    double min_thrust = 0;  // N
  };
  Check check(const Trajectory& trajectory) const;

 private:
  void unpack(const Eigen::VectorXd& x);
  double waypoint_penalty();

  const Corridor* corridor_ = nullptr;
  RobotLimits limits_;
  GcopterOptions options_;
  FlatThrust flat_{1.5, 9.81};
  int pieces_ = 0;
  MinJerkSpline spline_;
  Eigen::VectorXd x0_, fixed_T_;
  // Scratch, allocated in setup.
  Eigen::Matrix3Xd q_, dK_dq_;
  Eigen::VectorXd T_, dK_dT_;
  Eigen::MatrixX3d dK_dc_;
};

class GcopterBackEnd : public BackEnd {
 public:
  static ParamSpecs param_specs();
  explicit GcopterBackEnd(const ParamValues& values);
  explicit GcopterBackEnd(const GcopterOptions& options) : options_(options) {}
  BackEndResult optimize(const BackEndRequest& request) override;

 private:
  GcopterOptions options_;
};

}  // namespace mpb

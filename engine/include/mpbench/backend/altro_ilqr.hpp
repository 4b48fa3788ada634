#pragma once
// The inner solver of ALTRO: iLQR on the augmented Lagrangian for fixed multipliers and
// penalty. Riccati backward pass on the 12-D error state with Levenberg-Marquardt-style
// regularisation of Quu (raised on a failed factorisation or line search, lowered on success),
// forward rollout of the closed-loop policy u = u_bar + K (x (-) x_bar) + alpha d with a
// backtracking line search on the ratio of actual to expected decrease.
#include <vector>

#include <Eigen/Core>

#include "mpbench/backend/altro_constraints.hpp"
#include "mpbench/backend/altro_cost.hpp"
#include "mpbench/backend/altro_dynamics.hpp"

namespace mpb {

struct IlqrOptions {
  int max_iterations = 30;           // per inner solve
  double cost_tolerance = 1e-4;      // converged when the accepted decrease is below this
  double gradient_tolerance = 1e-3;  // ... or max_k |d_k| / (1 + |u_k|) is below this
  int line_search_steps = 10;        // alpha = 1, 1/2, ..., then raise the regularisation
  double min_decrease_ratio = 1e-4;  // accept a step when actual / expected exceeds this
  double regularization_min = 1e-8;
  double regularization_max = 1e8;  // beyond this the inner solve gives up (stalled)
  double regularization_scale = 10.0;
};

enum class IlqrStatus { converged, max_iterations, stalled };

// Work done, for diagnosing slow solves (each backward pass is N Riccati steps, each rollout N
// RK4 steps).
struct IlqrWork {
  int backward_passes = 0;
  int rollouts = 0;
};

class IlqrSolver {
 public:
  // Allocates every per-knot buffer for a horizon of `knots` states.
  explicit IlqrSolver(int knots);

  // Improves (X, U) in place; X[0] is fixed. `iterations` is incremented once per backward pass
  // that led to an accepted step or to giving up; `budget` caps them.
  IlqrStatus solve(const AltroDynamics& dynamics, const AltroCost& cost,
                   const AltroConstraints& constraints, std::vector<AltroState>& X,
                   std::vector<Eigen::Vector4d>& U, const IlqrOptions& options, int budget,
                   int& iterations);

  const IlqrWork& work() const { return work_; }

  // Augmented objective of a trajectory.
  static double objective(const AltroCost& cost, const AltroConstraints& constraints,
                          const std::vector<AltroState>& X, const std::vector<Eigen::Vector4d>& U);

 private:
  bool backward_pass(const AltroCost& cost, const AltroConstraints& constraints,
                     const std::vector<AltroState>& X, const std::vector<Eigen::Vector4d>& U);
  int knots_;
  double rho_ = 0;
  IlqrWork work_;
  double expected_linear_ = 0, expected_quadratic_ = 0;  // dJ(alpha) = a lin + a^2 quad
  std::vector<AltroStateMatrix> A_;
  std::vector<AltroInputMatrix> B_;
  std::vector<Eigen::Matrix<double, kAltroInputDim, kAltroErrorDim>> K_;
  std::vector<Eigen::Vector4d> d_;
  std::vector<AltroState> X_try_;
  std::vector<Eigen::Vector4d> U_try_;
};

}  // namespace mpb

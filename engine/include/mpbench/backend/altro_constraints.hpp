#pragma once
// The augmented Lagrangian of ALTRO (Howell, Jackson, Manchester, "ALTRO: A Fast Solver for
// Constrained Trajectory Optimization", IROS 2019): per-knot inequality constraints c(x, u) <= 0
// enter the iLQR cost as (max(0, lambda + mu c)^2 - lambda^2) / (2 mu); after each inner solve
// the multipliers take lambda <- max(0, lambda + mu c) and the penalty grows by a fixed factor.
// Constraints: the knot's corridor half-spaces A p <= b (knots 1..N; knot 0 is the fixed start),
// per-rotor thrust bounds (knots 0..N-1) and the speed bound |v| <= v_max (knots 1..N).
#include <vector>

#include <Eigen/Core>

#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/corridor/polytope.hpp"

namespace mpb {

struct AltroPenalty {
  double initial = 1.0;   // mu at the first outer iteration
  double scaling = 10.0;  // mu <- scaling * mu after each outer iteration still infeasible
  double max = 1e8;       // cap, to keep the iLQR subproblem well conditioned
};

struct AltroBounds {
  double thrust_min = 0;  // N per rotor
  double thrust_max = 0;  // N per rotor
  double v_max = 0;       // m/s
};

class AltroConstraints {
 public:
  // knot_polytope[k] indexes `polytopes` for each knot; allocates every multiplier here.
  AltroConstraints(const std::vector<Polytope>& polytopes, const std::vector<int>& knot_polytope,
                   const AltroBounds& bounds, const AltroPenalty& penalty);

  int knots() const { return static_cast<int>(knot_polytope_.size()); }
  // Augmented Lagrangian terms at knot k; u is ignored at the last knot.
  double value(int k, const QuadrotorState& x, const Eigen::Vector4d& u) const;
  // Adds gradient and Gauss-Newton Hessian of value() in (dx, du).
  void add_expansion(int k, const QuadrotorState& x, const Eigen::Vector4d& u, AltroError& lx,
                     Eigen::Vector4d& lu, AltroStateMatrix& lxx, Eigen::Matrix4d& luu) const;

  void update_multipliers(const std::vector<QuadrotorState>& X,
                          const std::vector<Eigen::Vector4d>& U);
  // Returns false when the penalty is already at its cap.
  bool increase_penalty();
  double penalty() const { return mu_; }

  // Largest violation max(0, c) over all knots, in the constraints' units (m, N, m/s).
  double max_violation(const std::vector<QuadrotorState>& X,
                       const std::vector<Eigen::Vector4d>& U) const;

 private:
  // c for the knot: corridor faces, then 8 thrust bounds, then speed. Fills c_ (no allocation).
  void evaluate(int k, const QuadrotorState& x, const Eigen::Vector4d& u, Eigen::VectorXd& c) const;
  bool has_state_constraints(int k) const { return k > 0; }
  bool has_input_constraints(int k) const { return k + 1 < knots(); }

  const std::vector<Polytope>* polytopes_;
  std::vector<int> knot_polytope_;
  AltroBounds bounds_;
  AltroPenalty options_;
  double mu_;
  std::vector<Eigen::VectorXd> lambda_;  // per knot, same layout as evaluate()
  mutable Eigen::VectorXd c_;            // scratch sized for the largest knot
};

}  // namespace mpb

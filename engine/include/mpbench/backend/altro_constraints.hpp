#pragma once
// The augmented Lagrangian of ALTRO (Howell, Jackson, Manchester, "ALTRO: A Fast Solver for
// Constrained Trajectory Optimization", IROS 2019): per-knot inequality constraints c(x) <= 0
// enter the iLQR cost as (max(0, lambda + mu c)^2 - lambda^2) / (2 mu); after each inner solve
// the multipliers take lambda <- max(0, lambda + mu c) and the penalty grows by a fixed factor.
// Constraints, at knots 1..N (knot 0 is the fixed start): the knot's corridor half-spaces
// A p <= b, the per-rotor thrust bounds (thrusts are part of the state) and |v| <= v_max.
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
  // m; knots keep this far inside every face: A p <= b - margin. A face of a polytope that holds
  // the start or the goal gets at most that point's own distance to it, so a start or goal close
  // to a face stays feasible.
  double corridor_margin = 0;
};

// Largest violations max(0, c) over all knots: of the thrust and speed bounds (N, m/s), and of
// the corridor faces including the margin (m; 0.01 there still leaves a knot margin - 0.01
// inside its polytope).
struct AltroViolation {
  double limits = 0;
  double corridor = 0;
};

class AltroConstraints {
 public:
  // knot_polytope[k] indexes `polytopes` for each knot; `anchors` are the start and the goal
  // (see AltroBounds::corridor_margin). Allocates every multiplier here.
  AltroConstraints(const std::vector<Polytope>& polytopes, const std::vector<int>& knot_polytope,
                   const std::vector<Eigen::Vector3d>& anchors, const AltroBounds& bounds,
                   const AltroPenalty& penalty);

  int knots() const { return static_cast<int>(knot_polytope_.size()); }
  // Augmented Lagrangian terms at knot k.
  double value(int k, const AltroState& x) const;
  // Adds gradient and Gauss-Newton Hessian of value() in dx.
  void add_expansion(int k, const AltroState& x, AltroError& lx, AltroStateMatrix& lxx) const;

  void update_multipliers(const std::vector<AltroState>& X);
  // Lets the solution choose its timing through the corridor: a knot outside its polytope (with
  // the margin) moves to a neighbouring one that holds it, keeping the sequence non-decreasing;
  // the face multipliers of a moved knot restart at zero. Returns how many knots moved.
  int reassign(const std::vector<AltroState>& X);
  const std::vector<int>& knot_polytope() const { return knot_polytope_; }
  // Returns false when the penalty is already at its cap.
  bool increase_penalty();
  double penalty() const { return mu_; }

  AltroViolation violation(const std::vector<AltroState>& X) const;
  // The larger of the two, in the constraints' units (m, N, m/s).
  double max_violation(const std::vector<AltroState>& X) const;

 private:
  // c for the knot: 8 thrust bounds, the speed, then the corridor faces. Fills the first rows(k)
  // entries of c (no allocation).
  void evaluate(int k, const AltroState& x, Eigen::VectorXd& c) const;
  int rows(int k) const;

  const std::vector<Polytope>* polytopes_;
  std::vector<int> knot_polytope_;
  AltroBounds bounds_;
  AltroPenalty options_;
  double mu_;
  std::vector<Eigen::VectorXd> margin_;  // per polytope, per face
  std::vector<Eigen::VectorXd> lambda_;  // per knot, same layout as evaluate(), largest size
  mutable Eigen::VectorXd c_;            // scratch sized for the largest knot
};

}  // namespace mpb

#pragma once
// ALTRO back-end (Howell, Jackson, Manchester, IROS 2019; paper, section IV-B): full rigid-body
// quadrotor dynamics with four rotor thrusts as inputs, fixed knot spacing, iLQR inside an
// augmented Lagrangian with per-knot corridor, thrust and speed constraints. No time
// allocation: the horizon is the front-end's duration (see altro_reference.hpp). docs/altro.md
// has the model, the weights and the measured solve times.
#include <vector>

#include "mpbench/backend/altro_constraints.hpp"
#include "mpbench/backend/altro_cost.hpp"
#include "mpbench/backend/altro_ilqr.hpp"
#include "mpbench/backend/altro_reference.hpp"
#include "mpbench/backend/backend.hpp"
#include "mpbench/core/params.hpp"

namespace mpb {

struct AltroOptions {
  AltroHorizonOptions horizon;
  AltroCostWeights weights;
  AltroPenalty penalty;
  IlqrOptions ilqr;
  int substeps = 4;  // RK4 steps per knot interval (altro_dynamics.hpp: why more than one)
  // m; the knots keep this far inside each corridor face, so the flight between knots (which
  // can bulge a few centimetres past a face that a knot rides) stays inside the corridor.
  double corridor_margin = 0.05;
  // After each inner solve a knot outside its polytope may move to a neighbouring one that holds
  // it (AltroConstraints::reassign): the solution, not the reference, picks when it passes from
  // one polytope to the next, as a time allocation would.
  bool reassign_polytopes = true;
  // Kinodynamic plans (references with velocities) seed the solve with their flat states tracked
  // by LQR (altro_initial_guess.hpp) when that starts lower than the hover rollout.
  bool seed_from_plan = true;
  double constraint_tolerance = 1e-3;  // N, m/s: largest thrust or speed violation still solved
  // m; largest excursion of a knot past its margin-shifted face still counted as solved: the knot
  // is then at least corridor_margin - corridor_tolerance inside the polytope itself.
  double corridor_tolerance = 0.01;
  int max_outer_iterations = 15;  // augmented Lagrangian updates
  int max_iterations = 300;       // iLQR iterations in total (the deterministic cap)
  // m; the goal is a soft (terminal) cost, so a feasible solve that ends farther than this from
  // the plan's end is reported as `infeasible` rather than `solved`.
  double goal_tolerance = 0.3;
};

// The solver's own view of a solve: the knot states (with their rotor thrusts) and the thrust
// rates behind the Trajectory.
struct AltroSolution {
  BackEndResult result;
  std::vector<AltroState> states;             // one per knot, dt apart
  std::vector<Eigen::Vector4d> thrust_rates;  // one per interval (knots - 1), N/s per rotor
  std::vector<int> knot_polytope;             // the corridor polytope each knot was held in
  double dt = 0;
  IlqrWork work;
  int outer_iterations = 0;
  double goal_error = 0;  // m, last knot to the terminal target
  bool seeded = false;    // the solve started from the plan's tracked flat states, not hover
};

class AltroBackEnd : public BackEnd {
 public:
  static ParamSpecs param_specs();
  explicit AltroBackEnd(const ParamValues& values);
  explicit AltroBackEnd(const AltroOptions& options) : options_(options) {}

  BackEndResult optimize(const BackEndRequest& request) override { return solve(request).result; }
  AltroSolution solve(const BackEndRequest& request) const;
  const AltroOptions& options() const { return options_; }

 private:
  AltroOptions options_;
};

}  // namespace mpb

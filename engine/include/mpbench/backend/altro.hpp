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
  double constraint_tolerance = 1e-3;  // m, N, m/s: largest violation still counted as solved
  int max_outer_iterations = 15;       // augmented Lagrangian updates
  int max_iterations = 300;            // iLQR iterations in total (the deterministic cap)
  // m; the goal is a soft (terminal) cost, so a feasible solve that ends farther than this from
  // the plan's end is reported as `infeasible` rather than `solved`.
  double goal_tolerance = 0.3;
};

// The solver's own view of a solve: the knot states and rotor thrusts behind the Trajectory.
struct AltroSolution {
  BackEndResult result;
  std::vector<QuadrotorState> states;    // one per knot, dt apart
  std::vector<Eigen::Vector4d> thrusts;  // one per interval (knots - 1), N per rotor
  double dt = 0;
  IlqrWork work;
  int outer_iterations = 0;
  double goal_error = 0;  // m, last knot to the terminal target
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

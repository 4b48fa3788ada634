#include "mpbench/backend/altro.hpp"

#include <cmath>
#include <vector>

#include "mpbench/backend/altro_initial_guess.hpp"
#include "mpbench/backend/altro_trajectory.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

ParamSpecs AltroBackEnd::param_specs() {
  const AltroOptions d;
  return {
      {"dt", d.horizon.dt, 0.02, 0.5, "s; fixed knot spacing (paper)", false, {}},
      {"substeps",
       static_cast<double>(d.substeps),
       1,
       16,
       "RK4 steps per knot interval (accuracy of the flown trajectory)",
       true,
       {}},
      {"cruise_fraction",
       d.horizon.cruise_fraction,
       0.1,
       1.0,
       "share of v_max at which geometric paths are timed",
       false,
       {}},
      {"turn_window",
       d.horizon.turn_window,
       0,
       10,
       "m; geometric paths slow to sqrt(a_max / curvature) over turns measured on this scale "
       "(0: no turn limit)",
       false,
       {}},
      {"kinodynamic_pace",
       d.horizon.kinodynamic_pace,
       0,
       1.0,
       "share of v_max below which kinodynamic plans are sped up where the turns allow (0: the "
       "plan's own clock)",
       false,
       {}},
      {"crawl_fraction",
       d.horizon.crawl_fraction,
       0,
       1.0,
       "share of v_max: kinodynamic plans slower than this on average crawl and get the pace",
       false,
       {}},
      {"paced_turn_window",
       d.horizon.paced_turn_window,
       0,
       10,
       "m; turn_window of the crawling kinodynamic plans flown at the pace (SST, Dispersion)",
       false,
       {}},
      {"smooth_geometric",
       d.horizon.smooth_geometric ? 1.0 : 0.0,
       0,
       1,
       "1: geometric paths are tracked as a minimum-jerk spline through their waypoints",
       true,
       {}},
      {"max_knots",
       static_cast<double>(d.horizon.max_knots),
       10,
       10000,
       "longest horizon accepted (knots)",
       true,
       {}},
      {"w_position", d.weights.position, 0, 1e5, "1/m^2; reference position tracking", false, {}},
      {"w_velocity",
       d.weights.velocity,
       0,
       1e5,
       "s^2/m^2; reference velocity tracking (kinodynamic front-ends)",
       false,
       {}},
      {"w_attitude", d.weights.attitude, 0, 1e5, "on 1 - |q . level|", false, {}},
      {"w_rate", d.weights.rate, 0, 1e5, "s^2/rad^2; body rates", false, {}},
      {"w_thrust", d.weights.thrust, 0, 1e5, "1/N^2; rotor thrust around hover", false, {}},
      {"w_thrust_rate",
       d.weights.thrust_rate,
       1e-8,
       1e5,
       "s^2/N^2; rotor thrust rate (the smoothness term)",
       false,
       {}},
      {"w_terminal",
       d.weights.terminal_position,
       0,
       1e7,
       "1/m^2; goal position (velocity gets a tenth, rates and hover thrust a hundredth)",
       false,
       {}},
      {"seed_from_plan",
       d.seed_from_plan ? 1.0 : 0.0,
       0,
       1,
       "1: kinodynamic plans seed the solve with their flat states tracked by LQR (0: hover)",
       true,
       {}},
      {"reassign_polytopes",
       d.reassign_polytopes ? 1.0 : 0.0,
       0,
       1,
       "1: knots may move to the neighbouring polytope that holds them after each update",
       true,
       {}},
      {"corridor_margin",
       d.corridor_margin,
       0,
       0.5,
       "m; knots keep this far inside every corridor face",
       false,
       {}},
      {"constraint_tolerance",
       d.constraint_tolerance,
       1e-6,
       1.0,
       "largest violation of the thrust (N) and speed (m/s) bounds still counted as solved",
       false,
       {}},
      {"corridor_tolerance",
       d.corridor_tolerance,
       1e-6,
       0.5,
       "m; largest excursion of a knot past its margin-shifted corridor face still counted as "
       "solved",
       false,
       {}},
      {"goal_tolerance",
       d.goal_tolerance,
       1e-3,
       10,
       "m; largest final distance to the goal",
       false,
       {}},
      {"max_outer",
       static_cast<double>(d.max_outer_iterations),
       1,
       100,
       "augmented Lagrangian updates",
       true,
       {}},
      {"max_inner",
       static_cast<double>(d.ilqr.max_iterations),
       1,
       1000,
       "iLQR iterations per augmented Lagrangian update",
       true,
       {}},
      {"max_iterations",
       static_cast<double>(d.max_iterations),
       1,
       100000,
       "iLQR iterations in total",
       true,
       {}},
      {"penalty_initial", d.penalty.initial, 1e-4, 1e4, "first penalty mu", false, {}},
      {"penalty_scaling", d.penalty.scaling, 1.5, 1000, "penalty growth per update", false, {}},
  };
}

AltroBackEnd::AltroBackEnd(const ParamValues& v) {
  options_.horizon.dt = v.get("dt");
  options_.horizon.cruise_fraction = v.get("cruise_fraction");
  options_.horizon.turn_window = v.get("turn_window");
  options_.horizon.kinodynamic_pace = v.get("kinodynamic_pace");
  options_.horizon.crawl_fraction = v.get("crawl_fraction");
  options_.horizon.paced_turn_window = v.get("paced_turn_window");
  options_.substeps = v.get_int("substeps");
  options_.horizon.max_knots = v.get_int("max_knots");
  options_.horizon.smooth_geometric = v.get_int("smooth_geometric") != 0;
  options_.weights.position = v.get("w_position");
  options_.weights.velocity = v.get("w_velocity");
  options_.weights.attitude = v.get("w_attitude");
  options_.weights.rate = v.get("w_rate");
  options_.weights.thrust = v.get("w_thrust");
  options_.weights.thrust_rate = v.get("w_thrust_rate");
  options_.weights.terminal_position = v.get("w_terminal");
  options_.weights.terminal_velocity = v.get("w_terminal") / 10;
  options_.weights.terminal_rate = v.get("w_terminal") / 100;
  options_.weights.terminal_thrust = v.get("w_terminal") / 100;
  options_.corridor_margin = v.get("corridor_margin");
  options_.reassign_polytopes = v.get_int("reassign_polytopes") != 0;
  options_.seed_from_plan = v.get_int("seed_from_plan") != 0;
  options_.constraint_tolerance = v.get("constraint_tolerance");
  options_.corridor_tolerance = v.get("corridor_tolerance");
  options_.goal_tolerance = v.get("goal_tolerance");
  options_.max_outer_iterations = v.get_int("max_outer");
  options_.ilqr.max_iterations = v.get_int("max_inner");
  options_.max_iterations = v.get_int("max_iterations");
  options_.penalty.initial = v.get("penalty_initial");
  options_.penalty.scaling = v.get("penalty_scaling");
}

AltroSolution AltroBackEnd::solve(const BackEndRequest& request) const {
  const Stopwatch clock;
  AltroSolution solution;
  BackEndResult& result = solution.result;
  auto fail = [&](BackEndStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.time_ms = clock.elapsed_ms();
    return solution;
  };
  if (!request.corridor) return fail(BackEndStatus::invalid_input, "altro: no corridor");
  if (!request.frontend) return fail(BackEndStatus::invalid_input, "altro: no front-end result");
  auto built =
      build_altro_reference(*request.frontend, *request.corridor, request.limits, options_.horizon);
  if (!built) return fail(BackEndStatus::invalid_input, built.error().message);
  const AltroReference& ref = *built;

  // Setup: everything the solve touches is allocated here.
  const QuadrotorParams params = QuadrotorParams::from_limits(request.limits);
  const AltroDynamics dynamics(params, ref.dt, options_.substeps);
  const AltroCost cost(ref, options_.weights, params.hover_thrust());
  AltroBounds bounds;
  bounds.thrust_min = request.limits.min_thrust / 4;
  bounds.thrust_max = params.rotor_max_thrust();
  bounds.v_max = request.limits.v_max;
  bounds.corridor_margin = options_.corridor_margin;
  AltroConstraints constraints(request.corridor->polytopes, ref.polytope, {ref.p.front(), ref.goal},
                               bounds, options_.penalty);
  const int knots = ref.knots();
  IlqrSolver ilqr(knots);
  std::vector<AltroState> X(knots);
  std::vector<Eigen::Vector4d> U(knots - 1, Eigen::Vector4d::Zero());
  X[0].body.p = ref.p[0];
  X[0].body.v = ref.has_velocity ? ref.v[0] : Eigen::Vector3d::Zero();
  X[0].thrust.setConstant(params.hover_thrust());
  for (int k = 0; k + 1 < knots; ++k) X[k + 1] = dynamics.step(X[k], U[k]);
  if (options_.seed_from_plan && ref.has_velocity) {
    // The plan's flat states tracked by LQR (altro_initial_guess.hpp), kept when it starts the
    // solve lower than hovering does.
    std::vector<AltroState> X_flat, X_seed(knots);
    std::vector<Eigen::Vector4d> U_flat, U_seed;
    flat_reference(ref, params, bounds.thrust_min, bounds.thrust_max, X_flat, U_flat);
    X_seed[0] = X[0];
    tracked_rollout(dynamics, X_flat, U_flat, bounds.thrust_min, bounds.thrust_max, X_seed, U_seed);
    const double J_seed = IlqrSolver::objective(cost, constraints, X_seed, U_seed);
    if (std::isfinite(J_seed) && J_seed < IlqrSolver::objective(cost, constraints, X, U)) {
      X.swap(X_seed);
      U.swap(U_seed);
      solution.seeded = true;
    }
  }

  int iterations = 0;
  bool solved = false, stalled = false;
  double violation = constraints.max_violation(X);
  // Feasible: the limits within constraint_tolerance, the knots within corridor_tolerance of
  // their margin-shifted faces.
  auto feasible = [&] {
    const AltroViolation v = constraints.violation(X);
    violation = std::max(v.limits, v.corridor);
    return v.limits < options_.constraint_tolerance && v.corridor < options_.corridor_tolerance;
  };
  for (int outer = 0; outer < options_.max_outer_iterations; ++outer) {
    ++solution.outer_iterations;
    const IlqrStatus inner = ilqr.solve(dynamics, cost, constraints, X, U, options_.ilqr,
                                        options_.max_iterations - iterations, iterations);
    if (feasible()) {
      solved = true;
      break;
    }
    if (iterations >= options_.max_iterations) break;
    if (options_.reassign_polytopes && constraints.reassign(X) > 0 && feasible()) {
      solved = true;
      break;
    }
    constraints.update_multipliers(X);
    if (!constraints.increase_penalty() && inner == IlqrStatus::stalled) {
      stalled = true;
      break;
    }
  }

  // Output: what the vehicle flies between the knots (altro_trajectory.hpp).
  bool finite = true;
  double objective = 0;
  for (int k = 0; k < knots; ++k) {
    finite = finite && X[k].body.p.allFinite() && X[k].body.v.allFinite() &&
             X[k].body.q.coeffs().allFinite() && X[k].body.w.allFinite() &&
             X[k].thrust.allFinite() && (k + 1 == knots || U[k].allFinite());
    objective += k + 1 < knots ? cost.stage(k, X[k], U[k]) : cost.terminal(X[k]);
  }
  result.iterations = iterations;
  result.cost = objective;
  result.max_violation = violation;
  if (!finite) return fail(BackEndStatus::crash, "altro: the solve diverged to non-finite states");
  result.trajectory = altro_trajectory(dynamics, X, U);
  solution.goal_error = (X.back().body.p - ref.goal).norm();
  if (solved && solution.goal_error > options_.goal_tolerance) {
    result.status = BackEndStatus::infeasible;
    result.reason =
        "altro: feasible but ends " + std::to_string(solution.goal_error) + " m from the goal";
  } else if (solved) {
    result.status = BackEndStatus::solved;
  } else if (stalled || iterations < options_.max_iterations) {
    result.status = BackEndStatus::constraint_violation;
    result.reason = "altro: max constraint violation " + std::to_string(violation) +
                    " above tolerance after the augmented Lagrangian updates";
  } else {
    result.status = BackEndStatus::max_iterations;
    result.reason = "altro: iteration cap " + std::to_string(options_.max_iterations) +
                    " reached with violation " + std::to_string(violation);
  }
  solution.states = std::move(X);
  solution.thrust_rates = std::move(U);
  solution.knot_polytope = constraints.knot_polytope();
  solution.dt = ref.dt;
  solution.work = ilqr.work();
  result.time_ms = clock.elapsed_ms();
  return solution;
}

}  // namespace mpb

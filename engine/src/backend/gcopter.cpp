#include "mpbench/backend/gcopter.hpp"

#include <LBFGS.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "mpbench/core/stopwatch.hpp"

namespace mpb {
namespace {

// T(tau): C2, positive, onto (0, inf) and with a smooth inverse (Wang et al. 2022, eq. (65)):
// quadratic growth for tau > 0, 1 / quadratic decay towards 0 for tau < 0.
double tau_to_T(double tau) {
  return tau > 0 ? (0.5 * tau + 1.0) * tau + 1.0 : 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}
double T_to_tau(double T) {
  return T > 1 ? std::sqrt(2.0 * T - 1.0) - 1.0 : 1.0 - std::sqrt(2.0 / T - 1.0);
}
double dT_dtau(double tau) {
  if (tau > 0) return tau + 1.0;
  const double den = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (den * den);
}

// C2 smoothing of max(0, x): x^3/mu^2 - x^4/(2 mu^3) on [0, mu], x - mu/2 beyond. Returns the
// value and writes the derivative.
double smoothed_l1(double x, double mu, double& derivative) {
  if (x <= 0) {
    derivative = 0;
    return 0;
  }
  if (x >= mu) {
    derivative = 1;
    return x - 0.5 * mu;
  }
  const double r = x / mu, r2 = r * r;
  derivative = r2 * (3.0 - 2.0 * r);
  return mu * r2 * r * (1.0 - 0.5 * r);
}

// Durations from the trapezoidal speed profile (v_max, a_max, at rest at both ends) over the
// whole path: piece i gets the time the profile takes from arc length s_i to s_{i+1}. A short
// first or last piece thus starts or ends slowly, as the robot does, rather than getting its
// length's share of the total time; that share makes a 0.1 m stub from rest last 0.05 s, a
// guess so stiff that the solver collapses the piece onto the start and leaves the next piece
// starting outside its polytope.
Eigen::VectorXd profile_durations(const std::vector<Eigen::Vector3d>& path, const RobotLimits& l) {
  const int n = static_cast<int>(path.size()) - 1;
  std::vector<double> s(path.size(), 0.0);
  for (int i = 0; i < n; ++i) s[i + 1] = s[i] + (path[i + 1] - path[i]).norm();
  const double total = s.back();
  // Cruise speed: v_max when the profile can reach it, else the peak of the triangle.
  const double v = std::min(l.v_max, std::sqrt(total * l.a_max));
  const double ramp = v * v / (2 * l.a_max);  // length of each of the two ramps
  const double cruise_time = (total - 2 * ramp) / v;
  auto time_at = [&](double x) {  // the profile's time at arc length x
    if (x <= ramp) return std::sqrt(2 * x / l.a_max);
    if (x <= total - ramp) return v / l.a_max + (x - ramp) / v;
    return 2 * v / l.a_max + cruise_time - std::sqrt(2 * std::max(0.0, total - x) / l.a_max);
  };
  Eigen::VectorXd T(n);
  for (int i = 0; i < n; ++i) T(i) = std::max(1e-2, time_at(s[i + 1]) - time_at(s[i]));
  return T;
}

constexpr int kSolverAttempts = 4;  // one solve plus up to three restarts

// LBFGSpp calls f(x, grad); this remembers the best point seen, because its line searches
// throw on failure after moving x.
struct Objective {
  GcopterProblem* problem;
  Eigen::VectorXd best_x;
  double best_f = INFINITY;
  int evaluations = 0;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const double f = problem->cost(x, g);
    ++evaluations;
    if (std::isfinite(f) && g.allFinite() && f < best_f) {
      best_f = f;
      best_x = x;  // same size every time: no allocation after the first
    }
    return f;
  }
};

// The feasibility test after (and between) solves: corridor excursion in m, speed and thrust
// excess relative to their limits.
struct Verdict {
  double max_violation = 0;
  bool feasible = false;
};
Verdict judge(const GcopterProblem::Check& check, const RobotLimits& l, const GcopterOptions& o) {
  const double speed_excess = std::max(0.0, check.max_speed / l.v_max - 1.0);
  const double thrust_excess =
      std::max(0.0, std::max(check.max_thrust - l.max_thrust, l.min_thrust - check.min_thrust) /
                        l.max_thrust);
  return {std::max({check.corridor, speed_excess, thrust_excess}),
          check.corridor <= o.corridor_tolerance && speed_excess <= o.limit_tolerance &&
              thrust_excess <= o.limit_tolerance};
}

}  // namespace

std::optional<std::string> GcopterOptions::invalid() const {
  if (!(rho >= 0) || !(weight_corridor > 0) || !(weight_waypoint >= 0) || !(weight_speed > 0) ||
      !(weight_thrust > 0))
    return "gcopter: rho and weight_waypoint must be >= 0 and the other penalty weights > 0";
  if (!(smoothing > 0) || !(corridor_margin >= 0)) return "gcopter: smoothing must be > 0";
  if (samples_per_piece < 2 || check_samples_per_piece < 2 || max_iterations < 1 || memory < 1)
    return "gcopter: samples, iterations and memory must be positive";
  return std::nullopt;
}

std::optional<std::string> GcopterProblem::setup(const Corridor& corridor,
                                                 const RobotLimits& limits,
                                                 const GcopterOptions& options) {
  if (corridor.polytopes.empty()) return "the corridor is empty";
  if (corridor.path.size() != corridor.polytopes.size() + 1)
    return "the corridor path does not have one more point than polytopes";
  for (const auto& p : corridor.path)
    if (!p.allFinite()) return "the corridor path has a non-finite point";
  for (const auto& P : corridor.polytopes)
    if (P.faces() == 0 || !P.A.allFinite() || !P.b.allFinite())
      return "a corridor polytope is empty or not finite";
  if (auto e = limits.invalid()) return *e;
  if (auto e = options.invalid()) return *e;
  double length = 0;
  for (size_t i = 0; i + 1 < corridor.path.size(); ++i)
    length += (corridor.path[i + 1] - corridor.path[i]).norm();
  if (!(length > 1e-6)) return "the path has zero length, so zero duration";

  corridor_ = &corridor;
  limits_ = limits;
  options_ = options;
  flat_ = FlatThrust(limits.mass, limits.gravity);
  pieces_ = static_cast<int>(corridor.polytopes.size());
  Eigen::Matrix3d head = Eigen::Matrix3d::Zero(), tail = Eigen::Matrix3d::Zero();
  head.col(0) = corridor.path.front();
  tail.col(0) = corridor.path.back();
  spline_.reset(head, tail, pieces_);

  const Eigen::VectorXd T0 = profile_durations(corridor.path, limits);
  fixed_T_ = T0;
  const int time_vars = options.optimize_time ? pieces_ : 0;
  x0_.resize(time_vars + 3 * (pieces_ - 1));
  for (int i = 0; i < time_vars; ++i) x0_(i) = T_to_tau(T0(i));
  for (int i = 0; i + 1 < pieces_; ++i) x0_.segment<3>(time_vars + 3 * i) = corridor.path[i + 1];

  q_.resize(3, pieces_ - 1);
  dK_dq_.resize(3, pieces_ - 1);
  T_.resize(pieces_);
  dK_dT_.resize(pieces_);
  dK_dc_.resize(6 * pieces_, 3);
  return std::nullopt;
}

void GcopterProblem::unpack(const Eigen::VectorXd& x) {
  const int time_vars = options_.optimize_time ? pieces_ : 0;
  for (int i = 0; i < pieces_; ++i) T_(i) = options_.optimize_time ? tau_to_T(x(i)) : fixed_T_(i);
  for (int i = 0; i + 1 < pieces_; ++i) q_.col(i) = x.segment<3>(time_vars + 3 * i);
  spline_.update(q_, T_);
}

double GcopterProblem::cost(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
  unpack(x);
  dK_dc_.setZero();
  dK_dT_.setZero();
  double cost = spline_.energy();
  spline_.add_energy_gradient(dK_dc_, dK_dT_);
  if (options_.optimize_time) {
    cost += options_.rho * T_.sum();
    dK_dT_.array() += options_.rho;
  }

  const int K = options_.samples_per_piece;
  const double mu = options_.smoothing;
  const double v2_max = limits_.v_max * limits_.v_max;
  const double f_mid = 0.5 * (limits_.max_thrust + limits_.min_thrust);
  const double f_rad2 = std::pow(0.5 * (limits_.max_thrust - limits_.min_thrust), 2);
  const Eigen::MatrixX3d& c_all = spline_.coefficients();
  for (int i = 0; i < pieces_; ++i) {
    const Polytope& P = corridor_->polytopes[i];
    const Eigen::Matrix<double, 6, 3> c = c_all.block<6, 3>(6 * i, 0);
    const double T = T_(i), h = T / K;
    for (int j = 0; j <= K; ++j) {
      const double s = j * h, s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
      Eigen::Matrix<double, 6, 1> b0, b1, b2, b3;
      b0 << 1, s, s2, s3, s4, s5;
      b1 << 0, 1, 2 * s, 3 * s2, 4 * s3, 5 * s4;
      b2 << 0, 0, 2, 6 * s, 12 * s2, 20 * s3;
      b3 << 0, 0, 0, 6, 24 * s, 60 * s2;
      const Eigen::Vector3d p = c.transpose() * b0, v = c.transpose() * b1, a = c.transpose() * b2,
                            jr = c.transpose() * b3;
      double penalty = 0, d = 0;
      Eigen::Vector3d gp = Eigen::Vector3d::Zero(), gv = Eigen::Vector3d::Zero(),
                      ga = Eigen::Vector3d::Zero();
      for (int f = 0; f < P.faces(); ++f) {
        const double viol = P.A.row(f).dot(p) - P.b(f) + options_.corridor_margin;
        if (viol <= 0) continue;
        penalty += options_.weight_corridor * smoothed_l1(viol, mu, d);
        gp += options_.weight_corridor * d * P.A.row(f).transpose();
      }
      const double v_viol = v.squaredNorm() - v2_max;
      if (v_viol > 0) {
        penalty += options_.weight_speed * smoothed_l1(v_viol, mu, d);
        gv += options_.weight_speed * d * 2.0 * v;
      }
      const double thrust = flat_.thrust(a);
      const double f_viol = (thrust - f_mid) * (thrust - f_mid) - f_rad2;
      if (f_viol > 0) {
        penalty += options_.weight_thrust * smoothed_l1(f_viol, mu, d);
        ga += options_.weight_thrust * d * 2.0 * (thrust - f_mid) * flat_.thrust_gradient(a);
      }
      if (penalty == 0) continue;
      // Trapezoid weight omega = h (halved at the ends); it scales with T, and each sample
      // time s = j T / K moves with T too.
      const double omega = (j == 0 || j == K) ? 0.5 * h : h;
      cost += omega * penalty;
      dK_dc_.block<6, 3>(6 * i, 0) +=
          omega * (b0 * gp.transpose() + b1 * gv.transpose() + b2 * ga.transpose());
      dK_dT_(i) += omega / T * penalty +
                   omega * (gp.dot(v) + gv.dot(a) + ga.dot(jr)) * static_cast<double>(j) / K;
    }
  }

  spline_.propagate_gradient(dK_dc_, dK_dT_, dK_dq_);
  cost += waypoint_penalty();
  const int time_vars = options_.optimize_time ? pieces_ : 0;
  for (int i = 0; i < time_vars; ++i) gradient(i) = dK_dT_(i) * dT_dtau(x(i));
  for (int i = 0; i + 1 < pieces_; ++i) gradient.segment<3>(time_vars + 3 * i) = dK_dq_.col(i);
  return cost;
}

// Interior waypoint i must lie in the overlap of polytopes i and i + 1. The integral already
// penalises it as the end sample of piece i and the start sample of piece i + 1, but with the
// trapezoid weight T / (2 K) of each piece, which vanishes as the piece gets short. A short piece
// is also the stiffest (jerk energy grows like T^-5), so on the default obstacle maps a 0.1-0.3 m
// piece could pull its waypoint 1-8 cm out of the neighbouring polytope and hold it there: the
// penalty's optimum itself was infeasible. This point penalty, whose weight does not shrink with
// T, keeps the waypoint in the overlap (GCOPTER gets the same by construction, placing waypoints
// in the overlap's V-representation). Adds to dK_dq_.
double GcopterProblem::waypoint_penalty() {
  double cost = 0, d = 0;
  for (int i = 0; i + 1 < pieces_; ++i)
    for (int side = 0; side < 2; ++side) {
      const Polytope& P = corridor_->polytopes[i + side];
      for (int f = 0; f < P.faces(); ++f) {
        const double viol = P.A.row(f).dot(q_.col(i)) - P.b(f) + options_.corridor_margin;
        if (viol <= 0) continue;
        cost += options_.weight_waypoint * smoothed_l1(viol, options_.smoothing, d);
        dK_dq_.col(i) += options_.weight_waypoint * d * P.A.row(f).transpose();
      }
    }
  return cost;
}

Trajectory GcopterProblem::trajectory(const Eigen::VectorXd& x) {
  unpack(x);
  return spline_.trajectory();
}

GcopterProblem::Check GcopterProblem::check(const Trajectory& trajectory) const {
  Check out;
  out.min_thrust = INFINITY;
  double start = 0;
  const int K = options_.check_samples_per_piece;
  for (int i = 0; i < trajectory.pieces(); ++i) {
    const double T = trajectory.piece_duration(i);
    const Polytope& P = corridor_->polytopes[i];
    for (int j = 0; j <= K; ++j) {
      // Sample inside the piece (the end points belong to both neighbours).
      const double t = std::min(start + T * j / K, start + T * (1 - 1e-12));
      out.corridor = std::max(out.corridor, P.violation(trajectory.position(t)));
      out.max_speed = std::max(out.max_speed, trajectory.velocity(t).norm());
      const double f = flat_.thrust(trajectory.acceleration(t));
      out.max_thrust = std::max(out.max_thrust, f);
      out.min_thrust = std::min(out.min_thrust, f);
    }
    start += T;
  }
  out.corridor = std::max(0.0, out.corridor);
  return out;
}

ParamSpecs GcopterBackEnd::param_specs() {
  const GcopterOptions d;
  return {
      {"rho", d.rho, 0.0, 1e6, "time regularisation weight (cost per second)", false, {}},
      {"weight_corridor",
       d.weight_corridor,
       1.0,
       1e9,
       "corridor penalty weight (per m s)",
       false,
       {}},
      {"weight_waypoint",
       d.weight_waypoint,
       0.0,
       1e9,
       "penalty weight (per m) holding each waypoint in its two polytopes' overlap",
       false,
       {}},
      {"weight_speed", d.weight_speed, 1.0, 1e9, "speed penalty weight (per m^2/s^2 s)", false, {}},
      {"weight_thrust", d.weight_thrust, 1.0, 1e9, "thrust penalty weight (per N^2 s)", false, {}},
      {"smoothing",
       d.smoothing,
       1e-6,
       1.0,
       "width of the C2 smoothing of the penalties",
       false,
       {}},
      {"corridor_margin",
       d.corridor_margin,
       0.0,
       0.5,
       "m; penalised distance inside each polytope",
       false,
       {}},
      {"samples_per_piece",
       static_cast<double>(d.samples_per_piece),
       2,
       256,
       "penalty samples (trapezoid intervals) per piece",
       true,
       {}},
      {"max_iterations",
       static_cast<double>(d.max_iterations),
       1,
       100000,
       "L-BFGS iteration cap",
       true,
       {}},
      {"memory", static_cast<double>(d.memory), 1, 64, "L-BFGS history length", true, {}},
      {"relative_cost_tolerance",
       d.relative_cost_tolerance,
       0.0,
       1.0,
       "stop when the cost changes less than this over 3 iterations",
       false,
       {}},
      {"optimize_time",
       1.0,
       0.0,
       1.0,
       "1: optimise piece durations; 0: keep the initial allocation",
       true,
       {}},
      {"corridor_tolerance",
       d.corridor_tolerance,
       0.0,
       1.0,
       "m; allowed corridor excursion when checking",
       false,
       {}},
      {"limit_tolerance",
       d.limit_tolerance,
       0.0,
       1.0,
       "allowed relative speed and thrust excess when checking",
       false,
       {}},
  };
}

GcopterBackEnd::GcopterBackEnd(const ParamValues& v) {
  options_.rho = v.get("rho");
  options_.weight_corridor = v.get("weight_corridor");
  options_.weight_waypoint = v.get("weight_waypoint");
  options_.weight_speed = v.get("weight_speed");
  options_.weight_thrust = v.get("weight_thrust");
  options_.smoothing = v.get("smoothing");
  options_.corridor_margin = v.get("corridor_margin");
  options_.samples_per_piece = v.get_int("samples_per_piece");
  options_.max_iterations = v.get_int("max_iterations");
  options_.memory = v.get_int("memory");
  options_.relative_cost_tolerance = v.get("relative_cost_tolerance");
  options_.optimize_time = v.get_int("optimize_time") != 0;
  options_.corridor_tolerance = v.get("corridor_tolerance");
  options_.limit_tolerance = v.get("limit_tolerance");
}

BackEndResult GcopterBackEnd::optimize(const BackEndRequest& request) {
  Stopwatch clock;
  BackEndResult result;
  auto finish = [&](BackEndStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.time_ms = clock.elapsed_ms();
    return result;
  };
  if (!request.corridor) return finish(BackEndStatus::invalid_input, "no corridor");
  GcopterProblem problem;
  if (auto e = problem.setup(*request.corridor, request.limits, options_))
    return finish(BackEndStatus::invalid_input, *e);

  LBFGSpp::LBFGSParam<double> param;
  param.m = options_.memory;
  param.epsilon = 1e-8;
  param.epsilon_rel = 1e-8;
  param.past = 3;
  param.delta = options_.relative_cost_tolerance;
  param.max_iterations = options_.max_iterations;
  param.max_linesearch = 64;
  // Weak Wolfe by backtracking: about 2 evaluations per iteration here, against 3-11 for the
  // strong-Wolfe zoom (LineSearchNocedalWright), which chases the penalty kinks.
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_WOLFE;
  LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchBacktracking> solver(param);

  Objective objective{&problem, problem.initial_guess(), INFINITY, 0};
  Eigen::VectorXd x = problem.initial_guess();
  double fx = 0;
  std::string solver_note;
  auto verdict_at = [&](const Eigen::VectorXd& at) {
    return judge(problem.check(problem.trajectory(at)), request.limits, options_);
  };
  // Two ways a run ends before the answer is good, each met by a restart from the best point
  // with a fresh history (a steepest-descent step), a few times, within the same cap:
  // - LBFGSpp's line searches throw when the quasi-Newton direction stops being a descent
  //   direction, which happens near the kinks of the smoothed penalties;
  // - the relative-cost test fires on a slow stretch while the trajectory is still outside the
  //   corridor or the limits: the restart also tightens the test tenfold, so the solver
  //   converges before a failure is declared.
  for (int attempt = 0; attempt < kSolverAttempts; ++attempt) {
    const int evaluations_before = objective.evaluations;
    param.max_iterations = options_.max_iterations - result.iterations;
    bool threw = false;
    try {
      result.iterations += solver.minimize(objective, x, fx);
      solver_note.clear();
    } catch (const std::exception& e) {
      // Iterations of an interrupted run are unknown; its evaluations bound them from above.
      result.iterations += std::max(1, objective.evaluations - evaluations_before);
      solver_note = std::string(" (line search stopped early: ") + e.what() + ")";
      threw = true;
    }
    if (result.iterations >= options_.max_iterations || !std::isfinite(objective.best_f)) break;
    if (!threw) {
      if (verdict_at(objective.best_x).feasible) break;
      param.delta *= 0.1;
    }
    x = objective.best_x;
  }
  if (!std::isfinite(objective.best_f))
    return finish(BackEndStatus::crash, "the objective was never finite" + solver_note);
  result.cost = objective.best_f;
  result.trajectory = problem.trajectory(objective.best_x);
  const GcopterProblem::Check check = problem.check(result.trajectory);
  const Verdict verdict = judge(check, request.limits, options_);
  result.max_violation = verdict.max_violation;
  if (verdict.feasible)
    return finish(BackEndStatus::solved, solver_note.empty() ? "" : solver_note.substr(1));
  std::ostringstream why;
  why << "corridor excursion " << check.corridor << " m, max speed " << check.max_speed
      << " m/s, thrust [" << check.min_thrust << ", " << check.max_thrust << "] N" << solver_note;
  const bool capped = result.iterations >= options_.max_iterations;
  return finish(capped ? BackEndStatus::max_iterations : BackEndStatus::constraint_violation,
                why.str());
}

}  // namespace mpb

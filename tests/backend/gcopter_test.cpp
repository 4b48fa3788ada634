#include "mpbench/backend/gcopter.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "backend/backend_fixtures.hpp"
#include "mpbench/backend/registry.hpp"

namespace mpb {
namespace {

Polytope box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Polytope p;
  p.A.resize(6, 3);
  p.b.resize(6);
  for (int k = 0; k < 3; ++k) {
    p.A.row(2 * k) = Eigen::RowVector3d::Unit(k);
    p.b(2 * k) = hi(k);
    p.A.row(2 * k + 1) = -Eigen::RowVector3d::Unit(k);
    p.b(2 * k + 1) = -lo(k);
  }
  return p;
}

// An L-shaped corridor of three boxes around the path (0,0,0) -> (4,0,0) -> (4,3,0) -> (4,3,2).
Corridor l_corridor(double half_width) {
  Corridor c;
  c.path = {{0, 0, 0}, {4, 0, 0}, {4, 3, 0}, {4, 3, 2}};
  const Eigen::Vector3d w = Eigen::Vector3d::Constant(half_width);
  for (size_t i = 0; i + 1 < c.path.size(); ++i)
    c.polytopes.push_back(
        box(c.path[i].cwiseMin(c.path[i + 1]) - w, c.path[i].cwiseMax(c.path[i + 1]) + w));
  return c;
}

// Relative error of an analytic gradient against central differences of the cost.
double gradient_error(GcopterProblem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  Eigen::VectorXd fd(x.size()), scratch(x.size());
  for (int k = 0; k < x.size(); ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
    Eigen::VectorXd xp = x, xm = x;
    xp(k) += h;
    xm(k) -= h;
    fd(k) = (problem.cost(xp, scratch) - problem.cost(xm, scratch)) / (2 * h);
  }
  return (fd - g).norm() / std::max(1e-12, fd.norm());
}

TEST(GcopterCost, GradientMatchesCentralDifferencesAndCatchesAPerturbedOne) {
  const Corridor corridor = l_corridor(0.3);
  RobotLimits limits;
  GcopterProblem problem;
  ASSERT_FALSE(problem.setup(corridor, limits, {}).has_value());
  // Short durations and waypoints pushed out of the overlaps: every penalty is active.
  Eigen::VectorXd x = problem.initial_guess();
  for (int i = 0; i < problem.pieces(); ++i) x(i) = -1.2 + 0.1 * i;
  x.tail(3 * (problem.pieces() - 1)) +=
      Eigen::VectorXd::LinSpaced(3 * (problem.pieces() - 1), 0.25, -0.4);
  Eigen::VectorXd g(x.size());
  problem.cost(x, g);
  const Trajectory t = problem.trajectory(x);
  const auto check = problem.check(t);
  ASSERT_GT(check.corridor, 0.05);
  ASSERT_GT(check.max_speed, limits.v_max);
  ASSERT_GT(check.max_thrust, limits.max_thrust);
  EXPECT_LT(gradient_error(problem, x, g), 1e-4);

  Eigen::VectorXd wrong = g;
  wrong(problem.pieces()) += 1e-3 * g.norm();  // one waypoint coordinate
  EXPECT_GT(gradient_error(problem, x, wrong), 1e-4);
}

TEST(Gcopter, FixedDurationsAndInactiveConstraintsGiveTheClosedFormQuintic) {
  // A wide corridor, loose limits: the optimal interior waypoints are those of the one-piece
  // rest-to-rest quintic over the total duration.
  const Corridor corridor = l_corridor(50);
  RobotLimits limits;
  limits.v_max = 50;
  limits.max_thrust = 1e4;
  GcopterOptions options;
  options.optimize_time = false;
  options.relative_cost_tolerance = 0;
  options.max_iterations = 200;
  FrontEndResult fe;
  BackEndRequest request;
  request.corridor = &corridor;
  request.frontend = &fe;
  request.limits = limits;
  const BackEndResult r = GcopterBackEnd(options).optimize(request);
  ASSERT_TRUE(r.success()) << r.reason;
  const double T = r.trajectory.duration();
  const Eigen::Vector3d p0 = corridor.path.front(), p1 = corridor.path.back();
  double worst = 0;
  for (double t = 0; t <= T; t += T / 200) {
    const double s = t / T;
    const Eigen::Vector3d expected =
        p0 + (p1 - p0) * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    worst = std::max(worst, (r.trajectory.position(t) - expected).norm());
  }
  EXPECT_LT(worst, 1e-4);
}

// The start allocation follows the trapezoidal speed profile (rest to rest, v_max 3, a_max 2):
// a 0.1 m first piece takes the profile's sqrt(2 * 0.1 / a_max) s, not its length's share.
TEST(Gcopter, InitialDurationsFollowTheSpeedProfile) {
  Corridor c;
  c.path = {{0, 0, 0}, {0.1, 0, 0}, {10.1, 0, 0}};
  c.polytopes = {box({-1, -1, -1}, {1, 1, 1}), box({-1, -1, -1}, {11, 1, 1})};
  GcopterProblem problem;
  const RobotLimits limits;
  ASSERT_FALSE(problem.setup(c, limits, {}).has_value());
  const Eigen::VectorXd& T = problem.initial_durations();
  ASSERT_EQ(T.size(), 2);
  EXPECT_NEAR(T(0), std::sqrt(2 * 0.1 / limits.a_max), 1e-12);
  const double total = 10.1 / limits.v_max + limits.v_max / limits.a_max;
  EXPECT_NEAR(T.sum(), total, 1e-12);
}

void expect_feasible(const test::PlanningMap& m, const Corridor& corridor, const BackEndResult& r,
                     const RobotLimits& limits) {
  ASSERT_TRUE(r.success()) << to_string(r.status) << ": " << r.reason;
  const Trajectory& t = r.trajectory;
  ASSERT_EQ(t.pieces(), static_cast<int>(corridor.polytopes.size()));
  EXPECT_LT((t.position(0) - corridor.path.front()).norm(), 1e-9);
  EXPECT_LT((t.position(t.duration()) - corridor.path.back()).norm(), 1e-9);
  EXPECT_LT(t.velocity(0).norm() + t.velocity(t.duration()).norm(), 1e-9);
  double start = 0;
  for (int i = 0; i < t.pieces(); ++i) {
    const double T = t.piece_duration(i);
    for (int j = 0; j <= 200; ++j) {
      const double time = start + T * j / 200.0;
      const Eigen::Vector3d p = t.position(time);
      ASSERT_LT(corridor.polytopes[i].violation(p), 0.01)
          << "piece " << i << " leaves its polytope";
      ASSERT_TRUE(m.raw.free(p)) << "collision at t=" << time;
      ASSERT_LE(t.velocity(time).norm(), 1.01 * limits.v_max);
      const double f =
          limits.mass * (t.acceleration(time) + Eigen::Vector3d(0, 0, limits.gravity)).norm();
      ASSERT_LE(f, 1.01 * limits.max_thrust);
      ASSERT_GE(f, limits.min_thrust - 0.01 * limits.max_thrust);
    }
    start += T;
  }
}

// Plans one random problem of at least 8 m on `m`; counts it in `attempted` when it has a path.
void solve_on(const test::PlanningMap& m, uint64_t seed, int& attempted) {
  Rng rng(seed);
  const Eigen::Vector3d start = test::random_free_point(m.inflated, rng);
  Eigen::Vector3d goal = test::random_free_point(m.inflated, rng);
  if ((goal - start).norm() < 8) return;
  const auto path = test::grid_path(m.inflated, start, goal);
  if (!path) return;
  ++attempted;
  const auto corridor = build_corridor(m.inflated, *path);
  ASSERT_TRUE(corridor.ok()) << corridor.error().message;
  auto backend = make_backend("gcopter");
  ASSERT_TRUE(backend.ok());
  FrontEndResult fe;
  fe.status = FrontEndStatus::solved;
  fe.path = *path;
  BackEndRequest request;
  request.map = &m.inflated;
  request.corridor = &*corridor;
  request.frontend = &fe;
  request.problem = {start, goal};
  const BackEndResult r = (*backend)->optimize(request);
  SCOPED_TRACE(seed);
  expect_feasible(m, *corridor, r, request.limits);
  EXPECT_GT(r.iterations, 0);
}

TEST(Gcopter, MazeAndObstacleProblemsStayInCorridorAndLimits) {
  const Eigen::Vector3d size(20, 10, 5);
  // Every attempted problem must succeed (failures are reported inside solve_on).
  int mazes = 0, forests = 0;
  for (uint64_t seed = 1; seed <= 20 && mazes < 3; ++seed)
    solve_on(test::maze_map(seed, size, 4), seed * 7, mazes);
  for (uint64_t seed = 1; seed <= 20 && forests < 3; ++seed)
    solve_on(test::obstacle_map(seed, size, 40), seed * 11, forests);
  EXPECT_EQ(mazes, 3);
  EXPECT_EQ(forests, 3);
}

// A corridor stored under tests/fixtures/ (path and polytopes of a real default obstacle problem,
// each face as [a_x, a_y, a_z, b] of a . x <= b).
Corridor stored_corridor(const std::string& name) {
  std::ifstream in(std::string(MPBENCH_FIXTURES) + "/" + name);
  const nlohmann::json j = nlohmann::json::parse(in);
  Corridor c;
  for (const auto& p : j.at("path")) c.path.emplace_back(p[0], p[1], p[2]);
  for (const auto& faces : j.at("polytopes")) {
    Polytope P;
    P.A.resize(static_cast<Eigen::Index>(faces.size()), 3);
    P.b.resize(static_cast<Eigen::Index>(faces.size()));
    for (size_t f = 0; f < faces.size(); ++f) {
      for (int k = 0; k < 3; ++k) P.A(static_cast<Eigen::Index>(f), k) = faces[f][k];
      P.b(static_cast<Eigen::Index>(f)) = faces[f][3];
    }
    c.polytopes.push_back(P);
  }
  return c;
}

BackEndResult solve_stored(const Corridor& corridor, const GcopterOptions& options) {
  FrontEndResult fe;
  BackEndRequest request;
  request.corridor = &corridor;
  request.frontend = &fe;
  return GcopterBackEnd(options).optimize(request);
}

// Two default obstacle problems on which gcopter used to stop early with a waypoint outside the
// corridor (see each fixture's description): a short stub at the start, and a short piece between
// long ones. Both must now converge inside the corridor, as the reference GCOPTER does (< 1 mm).
TEST(Gcopter, ConvergesOnStoredCorridorsWhereItUsedToStopEarly) {
  for (const char* name : {"gcopter_start_stub.json", "gcopter_short_piece.json"}) {
    SCOPED_TRACE(name);
    const Corridor corridor = stored_corridor(name);
    ASSERT_EQ(corridor.path.size(), corridor.polytopes.size() + 1);
    const GcopterOptions defaults;
    const BackEndResult r = solve_stored(corridor, defaults);
    EXPECT_TRUE(r.success()) << to_string(r.status) << ": " << r.reason;
    EXPECT_LE(r.max_violation, 1e-3);
    EXPECT_LT(r.iterations, defaults.max_iterations);
  }
}

// Why the waypoint penalty exists: without it, the short piece's stiffness holds a waypoint out
// of the neighbouring polytope until the iteration cap.
TEST(Gcopter, WithoutTheWaypointPenaltyAShortPieceKeepsItsWaypointOutside) {
  GcopterOptions options;
  options.weight_waypoint = 0;
  const BackEndResult r = solve_stored(stored_corridor("gcopter_short_piece.json"), options);
  EXPECT_FALSE(r.success());
  EXPECT_GT(r.max_violation, options.corridor_tolerance);
}

TEST(Gcopter, UnusableInputsAreClearFailures) {
  GcopterBackEnd backend{GcopterOptions{}};
  BackEndRequest request;
  EXPECT_EQ(backend.optimize(request).status, BackEndStatus::invalid_input);  // no corridor
  Corridor empty;
  request.corridor = &empty;
  EXPECT_EQ(backend.optimize(request).status, BackEndStatus::invalid_input);
  Corridor still = l_corridor(0.5);
  still.path = {{1, 0, 0}, {1, 0, 0}};
  still.polytopes.resize(1);
  request.corridor = &still;
  const BackEndResult zero = backend.optimize(request);
  EXPECT_EQ(zero.status, BackEndStatus::invalid_input);
  EXPECT_NE(zero.reason.find("zero"), std::string::npos);
  Corridor nan = l_corridor(0.5);
  nan.path[1].x() = NAN;
  request.corridor = &nan;
  EXPECT_EQ(backend.optimize(request).status, BackEndStatus::invalid_input);
}

TEST(Gcopter, DisjointPolytopesAreReportedNotSolved) {
  Corridor c = l_corridor(0.3);
  c.polytopes[1] = box({10, 10, 10}, {11, 11, 11});  // far from its neighbours
  BackEndRequest request;
  request.corridor = &c;
  const BackEndResult r = GcopterBackEnd(GcopterOptions{}).optimize(request);
  EXPECT_FALSE(r.success());
  EXPECT_TRUE(r.status == BackEndStatus::constraint_violation ||
              r.status == BackEndStatus::max_iterations)
      << to_string(r.status);
  EXPECT_GT(r.max_violation, 0.01);
}

}  // namespace
}  // namespace mpb

// The kinodynamic front-ends' state box (frontend/state_box.hpp): the exact motion test against
// dense sampling, the box itself, and MPL, Dispersion and SST keeping their plans inside the
// side faces and the ceiling where the best route runs along them.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "frontend/test_maps.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/frontend/state_box.hpp"
#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {
namespace {

// Per axis, the range p(t) sweeps over [0, T], from `n` equal steps.
std::pair<Eigen::Vector3d, Eigen::Vector3d> sampled_range(const Eigen::Vector3d& p0,
                                                          const Eigen::Vector3d& v0,
                                                          const Eigen::Vector3d& a0,
                                                          const Eigen::Vector3d& j, double T,
                                                          int n) {
  Eigen::Vector3d lo = p0, hi = p0;
  for (int k = 1; k <= n; ++k) {
    const double t = T * k / n;
    const Eigen::Vector3d p = p0 + t * (v0 + t * (a0 / 2 + t * j / 6));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

TEST(StateBox, MotionTestAgreesWithDenseSampling) {
  const StateBox box{{0, 0, 0}, {1, 1, 1}};
  Rng rng(17);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    Eigen::Vector3d p0, v0, a0, j;
    for (int i = 0; i < 3; ++i) {
      p0[i] = rng.uniform(0.0, 1.0);
      v0[i] = rng.uniform(-2.0, 2.0);
      a0[i] = rng.uniform(-4.0, 4.0);
      j[i] = trial % 3 == 0 ? 0.0 : rng.uniform(-8.0, 8.0);  // constant-acceleration pieces too
    }
    const double T = rng.uniform(0.05, 1.0);
    const auto [lo, hi] = sampled_range(p0, v0, a0, j, T, 4000);
    // Sampling misses a turning point by at most |a| (T / n)^2 / 8 < 1e-6 m here.
    const double slack = 1e-5;
    const bool clearly_in = (lo.array() >= slack).all() && (hi.array() <= 1 - slack).all();
    const bool clearly_out = (lo.array() < -slack).any() || (hi.array() > 1 + slack).any();
    if (clearly_in) {
      EXPECT_TRUE(box.contains_motion(p0, v0, a0, j, T)) << trial;
      ++inside;
    } else if (clearly_out) {
      EXPECT_FALSE(box.contains_motion(p0, v0, a0, j, T)) << trial;
      ++outside;
    }
  }
  EXPECT_GT(inside, 300);  // both answers are exercised
  EXPECT_GT(outside, 300);
}

TEST(StateBox, ATurningPointOutsideIsSeenWhenBothEndsAreInside) {
  const StateBox box{{0, 0, 0}, {1, 1, 1}};
  const Eigen::Vector3d zero(0, 0, 0), a0(-4.0, 0, 0);
  // x(t) = 0.5 + 2.2 t - 2 t^2: x(1) = 0.7, but x peaks at 1.105 at t = 0.55 s.
  const Eigen::Vector3d p0(0.5, 0.5, 0.5), v0(2.2, 0, 0);
  EXPECT_TRUE(box.contains(p0 + v0 + a0 / 2));
  EXPECT_FALSE(box.contains_motion(p0, v0, a0, zero, 1.0));
  // From 1.8 m/s the peak is 0.905 m.
  EXPECT_TRUE(box.contains_motion(p0, Eigen::Vector3d(1.8, 0, 0), a0, zero, 1.0));
  // A jerk piece, z(t) = 0.9 + t^2 - t^3: z(1) = 0.9, peak 1.048 at the root t = 2/3 of v(t).
  EXPECT_FALSE(box.contains_motion({0.5, 0.5, 0.9}, zero, {0, 0, 2}, {0, 0, -6}, 1.0));
  EXPECT_TRUE(box.contains_motion({0.5, 0.5, 0.9}, zero, {0, 0, 2}, {0, 0, -6}, 0.2));
  // And an end outside.
  EXPECT_FALSE(box.contains_motion(p0, {0, 0, 0.5}, zero, zero, 2.0));
}

TEST(StateBox, ShrinksTheSideFacesAndTheCeilingNotTheFloorAndYieldsToStartAndGoal) {
  const VoxelMap map(Eigen::Vector3d(1, 2, 3), 0.1, Eigen::Vector3i(40, 30, 20));  // 4 x 3 x 2 m
  const Problem inside{{2, 3, 4}, {4, 4, 4}};
  const StateBox box = kinodynamic_state_box(map, 0.05, inside);
  EXPECT_TRUE(box.lo.isApprox(Eigen::Vector3d(1.05, 2.05, 3.0)));
  EXPECT_TRUE(box.hi.isApprox(Eigen::Vector3d(4.95, 4.95, 4.95)));
  const StateBox whole = kinodynamic_state_box(map, 0.0, inside);
  EXPECT_EQ(whole.lo, map.origin());
  EXPECT_EQ(whole.hi, map.max_corner());
  // A start 2 cm from x = 1 and a goal 1 cm below the ceiling: the box holds them.
  const Problem near_faces{{1.02, 3, 4}, {4, 4, 4.99}};
  const StateBox yielded = kinodynamic_state_box(map, 0.05, near_faces);
  EXPECT_DOUBLE_EQ(yielded.lo.x(), 1.02);
  EXPECT_DOUBLE_EQ(yielded.hi.z(), 4.99);
  EXPECT_TRUE(yielded.contains(near_faces.start));
  EXPECT_TRUE(yielded.contains(near_faces.goal));
  EXPECT_DOUBLE_EQ(yielded.lo.y(), 2.05);  // the other faces keep the margin
  EXPECT_DOUBLE_EQ(yielded.hi.x(), 4.95);
}

// The three kinodynamic front-ends declare the same parameter.
TEST(StateBox, MplDispersionAndSstShareTheFaceMarginParameter) {
  for (const std::string name : {"mpl", "dispersion", "sst"}) {
    const auto specs = frontend_params(name);
    ASSERT_TRUE(specs.ok()) << name;
    const auto it = std::find_if(specs->begin(), specs->end(),
                                 [](const ParamSpec& s) { return s.name == "face_margin"; });
    ASSERT_NE(it, specs->end()) << name;
    EXPECT_EQ(it->default_value, face_margin_param().default_value) << name;
  }
}

// Where a planner's plan comes closest to the side faces and the ceiling: the smallest distance
// over its waypoints and states (negative: outside).
double face_distance(const FrontEndResult& r, const VoxelMap& map) {
  double d = std::numeric_limits<double>::infinity();
  auto visit = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d lo = p - map.origin(), hi = map.max_corner() - p;
    d = std::min({d, lo.x(), lo.y(), hi.x(), hi.y(), hi.z()});
  };
  for (const auto& p : r.path) visit(p);
  for (const auto& s : r.states) visit(s.p);
  return d;
}

FrontEndResult plan_with_margin(const std::string& planner, const VoxelMap& map,
                                const Problem& problem, double goal_threshold, double margin,
                                uint64_t seed) {
  auto made = make_frontend(planner, {{"face_margin", margin}});
  EXPECT_TRUE(made.ok()) << (made.ok() ? "" : made.error().message);
  FrontEndRequest req;
  req.map = &map;
  req.problem = problem;
  req.goal_threshold = goal_threshold;
  req.budget.iterations = 20000;
  req.seed = seed;
  return (*made)->plan(req);
}

// An inflated 6 x 3 x 2 m map at 0.1 m whose only way from x < 2.6 m to x > 3.4 m is a slot
// 0.3 m high under the ceiling: every route runs along the ceiling there.
VoxelMap slot_under_the_ceiling() {
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {6, 3, 2}, 0.1);
  test::fill_box(map, {26, 0, 0}, {33, 29, 16});
  return map;
}

class CeilingSlot : public testing::TestWithParam<std::string> {};

TEST_P(CeilingSlot, PlansKeepTheMarginWhereTheMapBoxAloneLetThemTouchTheCeiling) {
  const VoxelMap map = slot_under_the_ceiling();
  const Problem problem{{1.0, 1.5, 1.5}, {5.0, 1.5, 1.5}};
  const double margin = face_margin_param().default_value;
  const FrontEndResult kept = plan_with_margin(GetParam(), map, problem, 0.5, margin, 3);
  ASSERT_TRUE(kept.success()) << to_string(kept.status) << ": " << kept.reason;
  EXPECT_GE(face_distance(kept, map), margin - 1e-9);
  // Margin 0 is the map box alone, the rule before the margin: this plan comes closer.
  const FrontEndResult old = plan_with_margin(GetParam(), map, problem, 0.5, 0.0, 3);
  ASSERT_TRUE(old.success()) << to_string(old.status) << ": " << old.reason;
  EXPECT_LT(face_distance(old, map), margin);
}

// A start 2 cm below the ceiling and a goal 3 cm from the side face y = 0, both inside the margin
// (a hand-made problem: the trials' keep the robot radius from every face): the margin yields, so
// every planner still plans, and the rest of the plan keeps the margin from the other faces.
class MarginYields : public testing::TestWithParam<std::string> {};

TEST_P(MarginYields, AStartAndAGoalInsideTheMarginStillPlan) {
  const VoxelMap map = VoxelMap::covering({0, 0, 0}, {6, 3, 2}, 0.1);
  const Problem problem{{1.0, 1.5, 1.98}, {5.0, 0.03, 1.0}};
  const double margin = face_margin_param().default_value;
  const FrontEndResult r = plan_with_margin(GetParam(), map, problem, 0.5, margin, 3);
  ASSERT_TRUE(r.success()) << to_string(r.status) << ": " << r.reason;
  const StateBox box = kinodynamic_state_box(map, margin, problem);
  for (const auto& p : r.path) EXPECT_TRUE(box.contains(p)) << p.transpose();
  for (const auto& p : r.path) EXPECT_GE(map.max_corner().x() - p.x(), margin - 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Kinodynamic, CeilingSlot, testing::Values("dispersion", "sst"));
INSTANTIATE_TEST_SUITE_P(Kinodynamic, MarginYields, testing::Values("mpl", "dispersion", "sst"));

// An inflated 6 x 3 x 2 m map whose only way past x = 2.6-3.4 m is a slot 0.3 m wide along the
// side face y = 0. The lattices' rows of states there lie 1-2 cm from the face, so no route is
// left inside the margin: the search takes up the motions it deferred and plans as in the map
// box alone. With the slot closed (an infeasible problem), deferring costs no second search.
struct SideSlotCase {
  std::string planner;
  Problem problem;
};

class SideSlot : public testing::TestWithParam<SideSlotCase> {};

TEST_P(SideSlot, LatticeCrossesTheMarginOnlyWhenNoRouteIsLeftInsideIt) {
  const SideSlotCase& c = GetParam();
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {6, 3, 2}, 0.1);
  test::fill_box(map, {26, 3, 0}, {33, 29, 19});
  const double margin = face_margin_param().default_value;
  const FrontEndResult old = plan_with_margin(c.planner, map, c.problem, 0.5, 0.0, 3);
  ASSERT_TRUE(old.success()) << to_string(old.status) << ": " << old.reason;
  ASSERT_LT(face_distance(old, map), margin);  // the only route runs inside the margin
  const FrontEndResult r = plan_with_margin(c.planner, map, c.problem, 0.5, margin, 3);
  ASSERT_TRUE(r.success()) << to_string(r.status) << ": " << r.reason;
  EXPECT_EQ(r.path, old.path);
  EXPECT_GT(r.expansions, old.expansions);  // the box was exhausted first

  test::fill_box(map, {26, 0, 0}, {33, 2, 19});  // no way through at all
  nlohmann::json blind = {{"heuristic", "free_space"}, {"max_expansions", 1e6}};
  auto count = [&](double face_margin) {
    blind["face_margin"] = face_margin;
    auto made = make_frontend(c.planner, blind);
    EXPECT_TRUE(made.ok());
    FrontEndRequest req;
    req.map = &map;
    req.problem = c.problem;
    req.goal_threshold = 0.5;
    const FrontEndResult f = (*made)->plan(req);
    EXPECT_EQ(f.status, FrontEndStatus::no_path) << f.reason;
    return f.expansions;
  };
  const int64_t whole = count(0.0), deferred = count(margin);
  EXPECT_GT(whole, 100);  // the lattice was exhausted, not proved unreachable at once
  // Every reachable state expanded about once either way (the order differs, so reopenings may
  // too); a search repeated in the map box would need the box's states twice.
  EXPECT_LT(deferred, whole * 1.2) << whole << " " << deferred;
}

INSTANTIATE_TEST_SUITE_P(
    Lattices, SideSlot,
    testing::Values(SideSlotCase{"mpl", {{1.0, 0.6472, 1.0}, {5.0, 0.6472, 1.0}}},
                    SideSlotCase{"dispersion", {{1.0, 1.5, 1.0}, {5.0, 1.5, 1.0}}}),
    [](const testing::TestParamInfo<SideSlotCase>& info) { return info.param.planner; });

// Four of the six face exits of the idle paper run (main 5129e8c, docs/simulator.md): the
// obstacle map regenerated from its record, planned as the trial planned it (the floor rule's
// planning map, the trial's seed; MPL and Dispersion are deterministic, and they solved within a
// few hundred expansions, far below the cap used here). With the map box alone their front-end
// paths came within 0-3.3 cm of the face the flight later left by; with the margin they keep it.
struct ExitReplay {
  std::string planner;
  int map_index;
  uint64_t map_seed, seed;
  nlohmann::json params;  // the generator's, from the trial's map_params
  Eigen::Vector3d start, goal;
};

nlohmann::json obstacle_params(double fraction, double cylinder, double ellipsoid, double gate,
                               double polytope, double ring) {
  return {{"fraction", fraction},
          {"share_cylinder", cylinder},
          {"share_ellipsoid", ellipsoid},
          {"share_gate", gate},
          {"share_polytope", polytope},
          {"share_ring", ring},
          {"size_x", 20.0},
          {"size_y", 10.0},
          {"size_z", 5.0}};
}

const std::vector<ExitReplay>& exit_replays() {
  static const std::vector<ExitReplay> replays = {
      {"mpl",
       1207,
       6179064695137175,
       689671504200448,
       obstacle_params(0.024755705854568155, 0.11100306693394979, 0.30904078119599454,
                       0.2699305379637016, 0.7581211230056717, 0.8763790481633963),
       {18.816159772846515, 9.287837324165407, 2.3113158485765464},
       {0.3702593993355984, 9.354350040791104, 2.532368743249684}},
      {"mpl",
       1676,
       5720216711164015,
       8255962325496299,
       obstacle_params(0.21976612432371653, 0.05347163083554185, 0.7203986514323485,
                       0.7993259651799022, 0.3751605774491834, 0.08232561552425732),
       {15.345511799336748, 9.500764125799146, 0.6080078513876516},
       {2.2301310433010233, 4.276887606027545, 4.692854701622522}},
      {"dispersion",
       1553,
       4607412168389453,
       56041248561636,
       obstacle_params(0.1117256957485589, 0.733405869201568, 0.04981135220874777,
                       0.991061231538924, 0.6936239552355626, 0.5967695757132541),
       {16.874743264446362, 9.334079970126783, 2.999510313520772},
       {4.805055899694049, 0.49216791872747023, 4.493911117654724}},
      {"dispersion",
       1783,
       4909757027826928,
       1865199837386932,
       obstacle_params(0.21014364447350115, 0.061278383914248336, 0.07737535912465654,
                       0.9024932366402654, 0.16284312282884694, 0.11769748315641237),
       {17.211778782011972, 0.6913609019186094, 2.91382450377805},
       {0.4929439416608173, 5.27331881595128, 3.9738408599429453}},
  };
  return replays;
}

class FaceExitReplay : public testing::TestWithParam<ExitReplay> {};

TEST_P(FaceExitReplay, FrontEndPathNowKeepsTheMargin) {
  const ExitReplay& c = GetParam();
  auto env = generate_environment("obstacle", c.params, c.map_seed);
  ASSERT_TRUE(env.ok()) << env.error().message;
  // The trials' planning map (experiment/map_instance.hpp, trial_inflated_map).
  const VoxelMap map = inflated_with_faces(env->rasterize(0.1), 0.3, FaceMargins::floor(0.3));
  const Problem problem{c.start, c.goal};
  const double margin = face_margin_param().default_value;
  const FrontEndResult old = plan_with_margin(c.planner, map, problem, 1.0, 0.0, c.seed);
  ASSERT_TRUE(old.success()) << to_string(old.status) << ": " << old.reason;
  EXPECT_LT(face_distance(old, map), 0.034);  // as replayed in session 6: 0-3.3 cm
  const FrontEndResult kept = plan_with_margin(c.planner, map, problem, 1.0, margin, c.seed);
  ASSERT_TRUE(kept.success()) << to_string(kept.status) << ": " << kept.reason;
  EXPECT_GE(face_distance(kept, map), margin - 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Idle5129e8c, FaceExitReplay, testing::ValuesIn(exit_replays()),
                         [](const testing::TestParamInfo<ExitReplay>& info) {
                           return info.param.planner + std::to_string(info.param.map_index);
                         });

}  // namespace
}  // namespace mpb

// Every registered front-end, through the registry, on the same small maze and obstacle maps:
// the properties any planner's result must have, whatever its algorithm. New planners are picked
// up from frontend_names() automatically. Budgets are iteration counts, so runs are reproducible.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "frontend/test_maps.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

struct Scenario {
  VoxelMap map;  // inflated planning map
  Problem problem;
};

// A 10 x 6 x 3 m map of the given kind at 0.1 m, inflated by 0.3 m, with one connected problem.
const Scenario& scenario(const std::string& kind) {
  static std::map<std::string, Scenario> cache;
  if (auto it = cache.find(kind); it != cache.end()) return it->second;
  const nlohmann::json size = {{"size_x", 10.0}, {"size_y", 6.0}, {"size_z", 3.0}};
  auto env = generate_environment(kind, size, 11);
  EXPECT_TRUE(env.ok()) << (env.ok() ? "" : env.error().message);
  Scenario s{env->rasterize(0.1).inflated(0.3), {}};
  auto problems = sample_problems(s.map, env->record, 1, 11, 5.0);
  EXPECT_FALSE(problems.empty());
  if (!problems.empty()) s.problem = problems.front();
  return cache.emplace(kind, std::move(s)).first->second;
}

FrontEndRequest conformance_request(const VoxelMap& map, const Problem& problem,
                                    int64_t iterations) {
  FrontEndRequest req;
  req.map = &map;
  req.problem = problem;
  req.budget.iterations = iterations;
  req.seed = 7;
  return req;
}

// Planner variants beyond the registered defaults: "name:variant" -> (planner, parameters).
struct Variant {
  std::string label, planner;
  nlohmann::json params;
};
const std::vector<Variant>& variants() {
  static const std::vector<Variant> extra = {{"mpl:jerk", "mpl", {{"input", "jerk"}}}};
  return extra;
}
std::vector<std::string> labels() {
  std::vector<std::string> out = frontend_names();
  for (const auto& v : variants()) out.push_back(v.label);
  return out;
}

std::unique_ptr<FrontEnd> make(const std::string& label) {
  std::string name = label;
  nlohmann::json params;
  for (const auto& v : variants())
    if (v.label == label) {
      name = v.planner;
      params = v.params;
    }
  auto made = make_frontend(name, params);
  EXPECT_TRUE(made.ok()) << (made.ok() ? "" : made.error().message);
  return made.ok() ? std::move(*made) : nullptr;
}

class FrontEndConformance : public testing::TestWithParam<std::string> {};

void expect_valid_plan(const std::string& name, const std::string& kind) {
  const Scenario& s = scenario(kind);
  auto planner = make(name);
  ASSERT_TRUE(planner);
  const FrontEndRequest req = conformance_request(s.map, s.problem, 20000);
  const FrontEndResult r = planner->plan(req);
  ASSERT_TRUE(r.success()) << name << " on " << kind << ": " << to_string(r.status) << " "
                           << r.reason;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_LE((r.path.front() - s.problem.start).norm(), 1e-9);
  EXPECT_LE((r.path.back() - s.problem.goal).norm(), req.goal_threshold + 1e-9);
  for (size_t k = 1; k < r.path.size(); ++k)
    ASSERT_TRUE(s.map.segment_free(r.path[k - 1], r.path[k]))
        << name << " on " << kind << ": segment " << k << " of " << r.path.size() << " collides";
  EXPECT_NEAR(r.length_m, path_length(r.path), 1e-6);
  EXPECT_GE(r.length_m, (s.problem.start - r.path.back()).norm() - 1e-9);
  if (r.states.empty()) return;  // geometric planner
  // Kinodynamic planners: bounds per axis, as the acceleration inputs are boxes [-a_max, a_max]^3.
  EXPECT_LE((r.states.front().p - s.problem.start).norm(), 1e-9);
  EXPECT_GT(r.duration_s, 0);
  for (size_t k = 0; k < r.states.size(); ++k) {
    const TimedState& st = r.states[k];
    EXPECT_LE(st.v.cwiseAbs().maxCoeff(), req.limits.v_max + 1e-6) << name << " state " << k;
    EXPECT_LE(st.a.cwiseAbs().maxCoeff(), req.limits.a_max + 1e-6) << name << " state " << k;
    EXPECT_TRUE(s.map.free(st.p)) << name << " state " << k;
    if (k > 0) {
      EXPECT_GE(st.t, r.states[k - 1].t) << name << " state " << k;
    }
  }
  EXPECT_NEAR(r.states.back().t, r.duration_s, 1e-6);
}

TEST_P(FrontEndConformance, MazePathIsCollisionFreeFromStartToGoal) {
  expect_valid_plan(GetParam(), "maze");
}

TEST_P(FrontEndConformance, ObstaclePathIsCollisionFreeFromStartToGoal) {
  expect_valid_plan(GetParam(), "obstacle");
}

TEST_P(FrontEndConformance, SameSeedGivesTheSamePath) {
  const Scenario& s = scenario("obstacle");
  auto a = make(GetParam()), b = make(GetParam());
  ASSERT_TRUE(a && b);
  const FrontEndResult ra = a->plan(conformance_request(s.map, s.problem, 3000));
  const FrontEndResult rb = b->plan(conformance_request(s.map, s.problem, 3000));
  EXPECT_EQ(ra.status, rb.status);
  EXPECT_EQ(ra.expansions, rb.expansions);
  ASSERT_EQ(ra.path.size(), rb.path.size());
  for (size_t k = 0; k < ra.path.size(); ++k) EXPECT_EQ(ra.path[k], rb.path[k]) << k;
}

TEST_P(FrontEndConformance, EnclosedGoalFailsWithinTheBudget) {
  // A hollow box around the goal: free, but not reachable.
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(40, 30, 20));
  test::fill_box(map, {25, 10, 5}, {33, 18, 13});
  test::fill_box(map, {27, 12, 7}, {31, 16, 11}, false);
  Problem problem{map.to_center({5, 5, 5}), map.to_center({29, 14, 9})};
  auto planner = make(GetParam());
  ASSERT_TRUE(planner);
  FrontEndRequest req = conformance_request(map, problem, 2000);
  req.goal_threshold = 0.15;  // the goal region must not poke out of the box
  const FrontEndResult r = planner->plan(req);
  EXPECT_FALSE(r.success()) << GetParam();
  if (GetParam() == "jps" || GetParam() == "astar") {
    req.budget.iterations = 10000000;  // complete searches exhaust the region instead
    EXPECT_EQ(planner->plan(req).status, FrontEndStatus::no_path);
  }
}

TEST_P(FrontEndConformance, StartOrGoalBlockedOrOutsideIsReported) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(30, 20, 10));
  test::fill_box(map, {10, 5, 0}, {14, 9, 9});
  auto planner = make(GetParam());
  ASSERT_TRUE(planner);
  const Eigen::Vector3d free_a = map.to_center({2, 2, 2}), free_b = map.to_center({25, 15, 5});
  const Eigen::Vector3d inside = map.to_center({12, 7, 4}), outside(5.0, 1.0, 0.5);
  EXPECT_EQ(planner->plan(conformance_request(map, {inside, free_b}, 100)).status,
            FrontEndStatus::start_in_collision);
  EXPECT_EQ(planner->plan(conformance_request(map, {outside, free_b}, 100)).status,
            FrontEndStatus::start_in_collision);
  EXPECT_EQ(planner->plan(conformance_request(map, {free_a, inside}, 100)).status,
            FrontEndStatus::goal_in_collision);
  EXPECT_EQ(planner->plan(conformance_request(map, {free_a, outside}, 100)).status,
            FrontEndStatus::goal_in_collision);
}

INSTANTIATE_TEST_SUITE_P(All, FrontEndConformance, testing::ValuesIn(labels()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), ':', '_');
                           return name;
                         });

}  // namespace
}  // namespace mpb

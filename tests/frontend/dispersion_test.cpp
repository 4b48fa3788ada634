// Dispersion planner: primitives, the greedy lattice, its disk cache and the online search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "frontend/generated_case.hpp"
#include "frontend/test_maps.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/frontend/dispersion.hpp"
#include "mpbench/frontend/lattice.hpp"
#include "mpbench/frontend/lattice_cache.hpp"
#include "mpbench/frontend/lattice_primitive.hpp"
#include "mpbench/frontend/registry.hpp"

namespace mpb {
namespace {

namespace fs = std::filesystem;

LatticeParams small_lattice() {
  LatticeParams p;
  p.vertices = 12;
  p.samples = 400;
  return p;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("mpbench-lattice-" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(LatticePrimitive, MeetsBothEndStatesAndStaysWithinTheLimits) {
  const PrimitiveLimits limits;
  Rng rng(3);
  int solved = 0;
  for (int i = 0; i < 200; ++i) {
    LatticeState a, b;
    a.p = rng.uniform_in_box(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1));
    b.p = rng.uniform_in_box(Eigen::Vector3d::Constant(-2), Eigen::Vector3d::Constant(2));
    a.v = rng.uniform_in_box(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1));
    b.v = rng.uniform_in_box(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1));
    const auto m = solve_primitive(a, b, limits);
    if (!m) continue;
    ++solved;
    EXPECT_LE((m->position(0) - a.p).norm(), 1e-12);
    EXPECT_LE((m->velocity(0) - a.v).norm(), 1e-12);
    EXPECT_LE((m->position(m->duration) - b.p).norm(), 1e-9);
    EXPECT_LE((m->velocity(m->duration) - b.v).norm(), 1e-9);
    EXPECT_LE(m->duration, limits.max_duration);
    EXPECT_GE(m->cost, primitive_cost_lower_bound(a, b, limits));
    // Dense check of the limits, and the energy term against a midpoint-rule integral.
    double energy = 0;
    const int n = 2000;
    for (int k = 0; k <= n; ++k) {
      const double t = m->duration * k / n;
      EXPECT_LE(m->velocity(t).norm(), limits.v_max + 1e-9);
      EXPECT_LE(m->acceleration(t).norm(), limits.a_max + 1e-9);
      if (k < n) energy += m->acceleration(t + 0.5 * m->duration / n).squaredNorm();
    }
    energy *= m->duration / n;
    EXPECT_NEAR(m->cost, limits.rho * m->duration + energy, 1e-6 * m->cost);
  }
  EXPECT_GT(solved, 50);  // many such pairs are within reach
}

TEST(LatticePrimitive, NoPrimitiveWhenTheLimitsForbidIt) {
  PrimitiveLimits limits;
  limits.max_duration = 1.0;
  LatticeState a, b;
  b.p = {10, 0, 0};  // 10 m in 1 s at 3 m/s: impossible
  EXPECT_FALSE(solve_primitive(a, b, limits));
}

TEST(Lattice, GreedyDispersionIsNoWorseThanRandomChoicesOfTheSameSize) {
  // Enough vertices for the choice to matter: with very few, every set is about as far from
  // the hardest states, greedy or not.
  LatticeParams params = small_lattice();
  params.vertices = 24;
  params.half_extent = 0.5;
  const Lattice lattice = build_lattice(params);
  ASSERT_EQ(lattice.vertices.size(), 24u);
  EXPECT_EQ(lattice.vertices[0], LatticeState{});
  const auto samples = lattice_samples(params);
  EXPECT_DOUBLE_EQ(lattice_dispersion(lattice.vertices, samples, params), lattice.dispersion);
  ASSERT_TRUE(std::isfinite(lattice.dispersion));
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    // Random sets that, like the greedy one, contain the state at rest.
    std::vector<LatticeState> random{LatticeState{}};
    while (random.size() < lattice.vertices.size())
      random.push_back(samples[rng.uniform_int(1, static_cast<int64_t>(samples.size()) - 1)]);
    EXPECT_LE(lattice.dispersion, lattice_dispersion(random, samples, params)) << trial;
  }
}

TEST(Lattice, MoreVerticesExtendTheGreedySequenceAndNeverRaiseTheDispersion) {
  LatticeParams params = small_lattice();
  params.vertices = 6;
  const Lattice fewer = build_lattice(params);
  params.vertices = 12;
  const Lattice more = build_lattice(params);
  for (size_t i = 0; i < fewer.vertices.size(); ++i) EXPECT_EQ(fewer.vertices[i], more.vertices[i]);
  EXPECT_LE(more.dispersion, fewer.dispersion);
}

TEST(Lattice, EdgesJoinVerticesToTiledVerticesCheapestFirst) {
  const LatticeParams params = small_lattice();
  const Lattice lattice = build_lattice(params);
  const double period = 2 * params.half_extent;
  size_t total = 0;
  for (size_t i = 0; i < lattice.edges.size(); ++i) {
    total += lattice.edges[i].size();
    EXPECT_LE(static_cast<int>(lattice.edges[i].size()), params.max_degree);
    double previous = 0;
    for (const LatticeEdge& e : lattice.edges[i]) {
      const LatticePrimitive& m = e.primitive;
      EXPECT_EQ(m.p0, lattice.vertices[i].p);
      EXPECT_EQ(m.v0, lattice.vertices[i].v);
      const LatticeState& to = lattice.vertices[e.target];
      EXPECT_LE((m.position(m.duration) - (to.p + period * e.tile.cast<double>())).norm(), 1e-9);
      EXPECT_LE((m.velocity(m.duration) - to.v).norm(), 1e-9);
      EXPECT_LE(m.cost, params.edge_factor * lattice.dispersion);
      EXPECT_LE(m.duration, params.limits.max_duration);
      EXPECT_GE(m.cost, previous);
      previous = m.cost;
    }
  }
  EXPECT_FALSE(lattice.edges[0].empty());  // a plan can leave the state at rest
  // The start's own list holds every capped edge of the state at rest, and more.
  EXPECT_GE(lattice.start_edges.size(), lattice.edges[0].size());
  for (const LatticeEdge& e : lattice.edges[0])
    EXPECT_NE(std::find(lattice.start_edges.begin(), lattice.start_edges.end(), e),
              lattice.start_edges.end());
  EXPECT_GT(total, lattice.vertices.size());
}

TEST(LatticeCache, RoundTripIsExactAndKeyed) {
  const fs::path dir = fresh_dir("roundtrip");
  const LatticeParams params = small_lattice();
  const Lattice built = build_lattice(params);
  const fs::path file = lattice_cache_file(dir, params);
  ASSERT_TRUE(save_lattice(built, file));
  const auto loaded = load_lattice(file, params);
  ASSERT_TRUE(loaded);
  EXPECT_TRUE(*loaded == built);
  // Other parameters never read this file, and a damaged file is rejected.
  LatticeParams other = params;
  other.edge_factor = 2.0;
  EXPECT_NE(lattice_cache_file(dir, other), file);
  EXPECT_FALSE(load_lattice(file, other));
  fs::resize_file(file, fs::file_size(file) / 2);
  EXPECT_FALSE(load_lattice(file, params));
  // No temporaries are left behind.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1);
}

TEST(LatticeCache, BuildsOnceSavesAndSharesAcrossThreads) {
  const fs::path dir = fresh_dir("shared");
  LatticeParams params = small_lattice();
  params.vertices = 10;
  std::shared_ptr<const Lattice> a, b;
  std::thread ta([&] { a = cached_lattice(params, dir); });
  std::thread tb([&] { b = cached_lattice(params, dir); });
  ta.join();
  tb.join();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a.get(), b.get());  // one build, one object
  EXPECT_TRUE(fs::exists(lattice_cache_file(dir, params)));
  const auto from_disk = load_lattice(lattice_cache_file(dir, params), params);
  ASSERT_TRUE(from_disk);
  EXPECT_TRUE(*from_disk == *a);
  EXPECT_TRUE(*a == build_lattice(params));
}

TEST(LatticeCache, DirectoryComesFromTheEnvironment) {
  // Restores the variables afterwards: other tests of this process read them.
  struct Saved {
    std::string name;
    std::optional<std::string> value;
  };
  std::vector<Saved> saved;
  for (const char* name : {"MPBENCH_CACHE_DIR", "XDG_CACHE_HOME", "HOME"}) {
    const char* v = std::getenv(name);
    saved.push_back({name, v ? std::optional<std::string>(v) : std::nullopt});
  }
  ::setenv("MPBENCH_CACHE_DIR", "/tmp/mpb-a", 1);
  EXPECT_EQ(lattice_cache_dir(), fs::path("/tmp/mpb-a"));
  ::unsetenv("MPBENCH_CACHE_DIR");
  ::setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
  EXPECT_EQ(lattice_cache_dir(), fs::path("/tmp/xdg/mpbench"));
  ::unsetenv("XDG_CACHE_HOME");
  ::setenv("HOME", "/tmp/home", 1);
  EXPECT_EQ(lattice_cache_dir(), fs::path("/tmp/home/.cache/mpbench"));
  for (const Saved& s : saved) {
    if (s.value)
      ::setenv(s.name.c_str(), s.value->c_str(), 1);
    else
      ::unsetenv(s.name.c_str());
  }
}

// --- the planner -------------------------------------------------------------------------

// A cache shared by the planner tests of every test process, so the lattice is built once.
class DispersionPlanner : public testing::Test {
 protected:
  void SetUp() override {
    ::setenv("MPBENCH_CACHE_DIR", (fs::path(testing::TempDir()) / "mpbench-dispersion").c_str(), 1);
  }
  static std::unique_ptr<FrontEnd> make(nlohmann::json params = nlohmann::json::object()) {
    params["vertices"] = 40;
    params["samples"] = 1200;
    auto values = resolve_params(DispersionFrontEnd::param_specs(), params, "dispersion");
    EXPECT_TRUE(values.ok()) << values.error().message;
    return std::make_unique<DispersionFrontEnd>(*values);
  }
};

// 10 x 5 x 3 m at 0.1 m: two 0.2 m walls across x, each with one 1.4 m square hole, inflated.
VoxelMap two_walls() {
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {10, 5, 3}, 0.1);
  auto wall = [&](int x0, int y0, int z0) {
    for (int x = x0; x <= x0 + 1; ++x)
      for (int y = 0; y < map.dims().y(); ++y)
        for (int z = 0; z < map.dims().z(); ++z)
          if (!(y >= y0 && y < y0 + 14 && z >= z0 && z < z0 + 14)) map.set_occupied({x, y, z});
  };
  wall(33, 5, 3);
  wall(66, 30, 13);
  return map.inflated(0.3);
}

using test::generated_case;
using test::GeneratedCase;

FrontEndRequest dispersion_request(const VoxelMap& map, Eigen::Vector3d start,
                                   Eigen::Vector3d goal) {
  FrontEndRequest r;
  r.map = &map;
  r.problem = {start, goal};
  r.budget.iterations = 200000;
  return r;
}

void expect_feasible_plan(const FrontEndRequest& request, const FrontEndResult& result) {
  ASSERT_TRUE(result.success()) << to_string(result.status) << ": " << result.reason;
  const auto& s = result.states;
  ASSERT_GE(s.size(), 2u);
  ASSERT_EQ(result.path.size(), s.size());
  EXPECT_EQ(s.front().p, request.problem.start);
  EXPECT_EQ(s.front().v, Eigen::Vector3d::Zero());
  EXPECT_LE((s.back().p - request.problem.goal).norm(), request.goal_threshold + 1e-9);
  EXPECT_NEAR(result.duration_s, s.back().t, 1e-9);
  const double v_max = request.limits.v_max, a_max = request.limits.a_max;
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(result.path[i], s[i].p);
    EXPECT_LE(s[i].v.norm(), v_max + 1e-9) << "state " << i;
    EXPECT_LE(s[i].a.norm(), a_max + 1e-9) << "state " << i;
    if (i == 0) continue;
    const double h = s[i].t - s[i - 1].t;
    ASSERT_GT(h, 0);
    // States of a trajectory with ||a|| <= a_max: velocity changes by at most a_max h, and the
    // trapezoid rule on velocity reproduces the position change to within a_max h^2 / 4.
    EXPECT_LE((s[i].v - s[i - 1].v).norm(), a_max * h + 1e-9) << "state " << i;
    EXPECT_LE((s[i].p - s[i - 1].p - 0.5 * h * (s[i].v + s[i - 1].v)).norm(),
              0.25 * a_max * h * h + 1e-9)
        << "state " << i;
    EXPECT_TRUE(request.map->segment_free(s[i - 1].p, s[i].p)) << "segment " << i;
  }
}

TEST_F(DispersionPlanner, PlansThroughTwoWallsWithinTheLimits) {
  const VoxelMap map = two_walls();
  const auto request = dispersion_request(map, {1, 1, 0.8}, {9, 4, 2.2});
  const auto result = make()->plan(request);
  expect_feasible_plan(request, result);
  EXPECT_GT(result.expansions, 0);
}

TEST_F(DispersionPlanner, TighterLimitsAreRespected) {
  const VoxelMap map = two_walls();
  auto request = dispersion_request(map, {1, 1, 0.8}, {9, 4, 2.2});
  request.limits.v_max = 2.0;
  request.limits.a_max = 1.5;
  expect_feasible_plan(request, make()->plan(request));
}

TEST_F(DispersionPlanner, DeterministicAlsoFromTwoThreads) {
  const VoxelMap map = two_walls();
  const auto request = dispersion_request(map, {1, 1, 0.8}, {9, 4, 2.2});
  const auto first = make()->plan(request);
  ASSERT_TRUE(first.success());
  FrontEndResult a, b;
  std::thread ta([&] { a = make()->plan(request); });
  std::thread tb([&] { b = make()->plan(request); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.path, first.path);
  EXPECT_EQ(b.path, first.path);
  EXPECT_EQ(a.expansions, first.expansions);
}

TEST_F(DispersionPlanner, EnclosedGoalExhaustsTheLatticeOrTheBudget) {
  VoxelMap raw = VoxelMap::covering({0, 0, 0}, {6, 4, 3}, 0.1);
  for (size_t k = 0; k < raw.cell_count(); ++k) {
    const Eigen::Vector3d d = raw.to_center(raw.unlinear(k)) - Eigen::Vector3d(4.5, 2, 1.5);
    const double m = d.cwiseAbs().maxCoeff();
    if (m >= 0.8 && m <= 1.0) raw.set_occupied(k);
  }
  const VoxelMap map = raw.inflated(0.3);
  // The free-space bound cannot see the enclosure: the search exhausts the reachable lattice.
  const nlohmann::json blind = {{"heuristic", "free_space"}};
  const auto result = make(blind)->plan(dispersion_request(map, {1, 1, 1}, {4.5, 2, 1.5}));
  EXPECT_EQ(result.status, FrontEndStatus::no_path);
  EXPECT_TRUE(result.states.empty());
  EXPECT_GT(result.expansions, 100);
  // The goal-distance field proves it at once: no successor lies in a cube that reaches it.
  const auto proved = make()->plan(dispersion_request(map, {1, 1, 1}, {4.5, 2, 1.5}));
  EXPECT_EQ(proved.status, FrontEndStatus::no_path);
  EXPECT_LE(proved.expansions, 1);

  auto capped = dispersion_request(map, {1, 1, 1}, {4.5, 2, 1.5});
  capped.budget.iterations = 5;
  const auto early = make(blind)->plan(capped);
  EXPECT_EQ(early.status, FrontEndStatus::timeout);
  EXPECT_EQ(early.expansions, 5);
}

// A start in a tube 0.6 m wide, where most of the capped edges out of rest are blocked, so the
// search takes the uncapped list out of rest. Nodes reached by that list were once born closed
// (two flags swapped), so they were never expanded and this plan was no_path.
TEST_F(DispersionPlanner, AStartInATubePlansThroughTheUncappedEdgesOutOfRest) {
  VoxelMap map = VoxelMap::covering({0, 0, 0}, {6, 3, 2}, 0.1);
  test::fill_box(map, {0, 0, 0}, {59, 29, 19});
  test::fill_box(map, {5, 12, 7}, {54, 17, 12}, false);  // x 0.5-5.5, y 1.2-1.8, z 0.7-1.3 m
  auto made = make_frontend("dispersion");
  ASSERT_TRUE(made.ok());
  FrontEndRequest req = dispersion_request(map, {1.0, 1.5, 1.0}, {5.0, 1.5, 1.0});
  req.goal_threshold = 0.5;
  const FrontEndResult r = (*made)->plan(req);
  ASSERT_TRUE(r.success()) << to_string(r.status) << ": " << r.reason;
  expect_feasible_plan(req, r);
}

// The obstacle-aware heuristic: on generated mazes the search reaches the goal with fewer
// expansions than with the straight-line bound (same weight, same lattice).
TEST_F(DispersionPlanner, DistanceFieldHeuristicExpandsFewerNodesInMazes) {
  int64_t field = 0, blind = 0;
  for (uint64_t seed : {3, 4, 5}) {
    const GeneratedCase c = generated_case("maze", seed, {{"p", 0.2}});
    const auto request = dispersion_request(c.map, c.problem.start, c.problem.goal);
    const auto a = make({{"heuristic_weight", 2.0}})->plan(request);
    const auto b = make({{"heuristic_weight", 2.0}, {"heuristic", "free_space"}})->plan(request);
    ASSERT_TRUE(a.success() && b.success()) << seed;
    field += a.expansions;
    blind += b.expansions;
  }
  EXPECT_LT(field * 4, blind * 3) << field << " vs " << blind;  // at least a quarter fewer
}

TEST_F(DispersionPlanner, BadStartOrGoalGivesTheMatchingStatus) {
  const VoxelMap map = two_walls();
  auto planner = make();
  EXPECT_EQ(planner->plan(dispersion_request(map, {3.4, 0.2, 0.2}, {9, 4, 2.2})).status,
            FrontEndStatus::start_in_collision);
  EXPECT_EQ(planner->plan(dispersion_request(map, {1, 1, 0.8}, {11, 4, 2.2})).status,
            FrontEndStatus::goal_in_collision);
}

TEST_F(DispersionPlanner, SolvesAGeneratedMazeAndObstacleMapWithTheDefaultLattice) {
  auto values = resolve_params(DispersionFrontEnd::param_specs(), nullptr, "dispersion");
  ASSERT_TRUE(values.ok());
  DispersionFrontEnd planner(*values);
  // The same fixed generated maps as the sampling planners' tests.
  for (const auto& [kind, seed] : {std::pair<std::string, int>{"maze", 21}, {"obstacle", 24}}) {
    const GeneratedCase c = generated_case(kind, seed);
    const auto request = dispersion_request(c.map, c.problem.start, c.problem.goal);
    SCOPED_TRACE(kind);
    expect_feasible_plan(request, planner.plan(request));
  }
}

}  // namespace
}  // namespace mpb

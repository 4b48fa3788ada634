// What a grid plan's time and budget cover (issue 14). Working memory sized to the map is set up
// by prepare(), outside the plan: the first plan on a thread then does the work of a repeat plan
// of the same request, counted here in page faults (the cost that made the first JPS plans of a
// run take 350-490 ms). The budget covers the plan's set-up and is checked before the first
// expansion: a spent or zero budget is `timeout` without a search.
#include <sys/resource.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "mpbench/frontend/astar.hpp"
#include "mpbench/frontend/grid_search.hpp"
#include "mpbench/frontend/jps.hpp"
#include "sanitizer_build.hpp"

namespace mpb {
namespace {

long minor_faults_of_this_thread() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

// Larger than glibc's largest mmap threshold (32 MB), so the 16-byte cell records (36 MB) are a
// fresh mapping whatever earlier tests freed: touching them always faults their pages in.
VoxelMap large_free_map() {
  return VoxelMap(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(260, 130, 68));
}

FrontEndRequest short_request(const VoxelMap& map) {
  FrontEndRequest req;
  req.map = &map;
  req.problem.start = {1.05, 1.05, 1.05};
  req.problem.goal = {4.05, 2.05, 1.55};
  req.budget.iterations = 100000;  // deterministic: both plans do the same search
  return req;
}

struct TwoPlans {
  FrontEndResult first, repeat;
  long first_faults = 0, repeat_faults = 0;
};

// On a new thread (so its thread-local search arrays are new), the same plan twice, each after
// prepare() as the runner does it (or without), with the page faults of each plan() call.
TwoPlans plan_twice_on_a_new_thread(FrontEnd& planner, const FrontEndRequest& req, bool prepare) {
  TwoPlans out;
  std::thread([&] {
    if (prepare) planner.prepare(req);
    const long f0 = minor_faults_of_this_thread();
    out.first = planner.plan(req);
    out.first_faults = minor_faults_of_this_thread() - f0;
    if (prepare) planner.prepare(req);
    const long f1 = minor_faults_of_this_thread();
    out.repeat = planner.plan(req);
    out.repeat_faults = minor_faults_of_this_thread() - f1;
  }).join();
  return out;
}

// A few pages of slack for the small heap blocks of the path and the result, which a new
// thread's allocator may have to fault in once; the arrays are ~10,000 pages.
constexpr long kSlackPages = 8;

TEST(GridPlanSetup, FirstPlanAfterPrepareDoesTheWorkOfARepeatPlan) {
  if (testing_support::kAddressSanitizer)  // ASan's quarantine and shadow pages fault on their own
    GTEST_SKIP() << "under ASan the page faults count the sanitizer's memory, not the search's";
  const VoxelMap map = large_free_map();
  const FrontEndRequest req = short_request(map);
  JpsFrontEnd jps{*resolve_params(JpsFrontEnd::param_specs(), nullptr, "jps")};
  AstarFrontEnd astar{*resolve_params(AstarFrontEnd::param_specs(), nullptr, "astar")};
  for (FrontEnd* planner : {static_cast<FrontEnd*>(&jps), static_cast<FrontEnd*>(&astar)}) {
    const TwoPlans plans = plan_twice_on_a_new_thread(*planner, req, true);
    ASSERT_TRUE(plans.first.success()) << plans.first.reason;
    ASSERT_TRUE(plans.repeat.success()) << plans.repeat.reason;
    EXPECT_EQ(plans.first.expansions, plans.repeat.expansions);
    EXPECT_EQ(plans.first.path, plans.repeat.path);
    EXPECT_LE(plans.first_faults, plans.repeat_faults + kSlackPages);
  }
}

bool transparent_huge_pages_always() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes((std::istreambuf_iterator<char>(in)), {});
  return modes.find("[always]") != std::string::npos;
}

// The measure above sees what it guards against: without prepare() the first plan faults the
// arrays in (36 MB of records alone: over 8,000 pages of 4 kB).
TEST(GridPlanSetup, WithoutPrepareTheFirstPlanFaultsItsArraysIn) {
  if (testing_support::kAddressSanitizer)  // ASan's quarantine and shadow pages fault on their own
    GTEST_SKIP() << "under ASan the page faults count the sanitizer's memory, not the search's";
  if (transparent_huge_pages_always())
    GTEST_SKIP() << "huge pages make the arrays a few dozen faults; the count cannot tell";
  const VoxelMap map = large_free_map();
  JpsFrontEnd jps{*resolve_params(JpsFrontEnd::param_specs(), nullptr, "jps")};
  const TwoPlans plans = plan_twice_on_a_new_thread(jps, short_request(map), false);
  ASSERT_TRUE(plans.first.success()) << plans.first.reason;
  EXPECT_EQ(plans.first.expansions, plans.repeat.expansions);
  EXPECT_GT(plans.first_faults, 8000);
  EXPECT_LE(plans.repeat_faults, kSlackPages);
}

// prepare_map() copies the map for the next search on that same map only: a search on another
// map, or a second search after the map changed, copies its map again.
TEST(GridPlanSetup, PreparedCopyServesOnlyTheNextSearchOnThatMap) {
  VoxelMap open(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(30, 12, 6));
  VoxelMap walled = open;
  for (int y = 0; y < 11; ++y)  // a wall at x = 15 with a gap at y = 11
    for (int z = 0; z < 6; ++z) walled.set_occupied({15, y, z}, true);
  GridSearch fresh, search;
  const Eigen::Vector3i from(2, 2, 2), to(28, 2, 2);
  const double open_cost =
      fresh.search(open, from, to, GridExpansion::jps, 1e9, -1, GridHeuristic::column).cost;
  const double walled_cost =
      fresh.search(walled, from, to, GridExpansion::jps, 1e9, -1, GridHeuristic::column).cost;
  ASSERT_GT(walled_cost, open_cost + 0.5);  // m: the detour through the gap
  search.prepare_map(open, GridHeuristic::column);
  EXPECT_DOUBLE_EQ(
      search.search(walled, from, to, GridExpansion::jps, 1e9, -1, GridHeuristic::column).cost,
      walled_cost);
  search.prepare_map(open, GridHeuristic::column);
  EXPECT_DOUBLE_EQ(
      search.search(open, from, to, GridExpansion::jps, 1e9, -1, GridHeuristic::column).cost,
      open_cost);
  for (int y = 0; y < 11; ++y)  // the prepared map changes after its one search
    for (int z = 0; z < 6; ++z) open.set_occupied({15, y, z}, true);
  EXPECT_DOUBLE_EQ(
      search.search(open, from, to, GridExpansion::jps, 1e9, -1, GridHeuristic::column).cost,
      walled_cost);
}

// Zero budgets, of either kind, end the plan before its first expansion.
TEST(GridPlanSetup, ZeroBudgetIsTimeoutWithoutSearching) {
  const VoxelMap map = large_free_map();
  JpsFrontEnd jps{*resolve_params(JpsFrontEnd::param_specs(), nullptr, "jps")};
  FrontEndRequest req = short_request(map);
  req.budget.iterations = 0;
  FrontEndResult r = jps.plan(req);
  EXPECT_EQ(r.status, FrontEndStatus::timeout);
  EXPECT_EQ(r.expansions, 0);
  EXPECT_NE(r.reason.find("before the search started"), std::string::npos) << r.reason;
  req.budget.iterations.reset();
  req.budget.time_ms = 0;
  r = jps.plan(req);
  EXPECT_EQ(r.status, FrontEndStatus::timeout);
  EXPECT_EQ(r.expansions, 0);
}

// The wall-clock budget runs from the plan's start, not from the end of the set-up: a plan whose
// clock started a second ago with a 100 ms budget is over it before searching. And a zero budget
// stops before the set-up's own answers: the column heuristic would show this goal unreachable
// (`no_path`) without an expansion, but the budget is checked first.
TEST(GridPlanSetup, BudgetCoversTheSetUpBeforeTheFirstExpansion) {
  VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(40, 20, 10));
  for (int y = 0; y < 20; ++y)  // a full-height wall across the map at x = 20
    for (int z = 0; z < 10; ++z) map.set_occupied({20, y, z}, true);
  GridSearch search;
  const Stopwatch second_ago(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  const auto late = search.search(map, {2, 2, 2}, {10, 15, 5}, GridExpansion::jps, 100, -1,
                                  GridHeuristic::column, 1, &second_ago);
  EXPECT_EQ(late.status, FrontEndStatus::timeout);
  EXPECT_EQ(late.expansions, 0);
  const auto in_time = search.search(map, {2, 2, 2}, {10, 15, 5}, GridExpansion::jps, 1e9, -1,
                                     GridHeuristic::column);
  EXPECT_EQ(in_time.status, FrontEndStatus::solved);
  EXPECT_GT(in_time.expansions, 0);
  const auto walled =
      search.search(map, {2, 2, 2}, {30, 10, 5}, GridExpansion::jps, 1e9, 0, GridHeuristic::column);
  EXPECT_EQ(walled.status, FrontEndStatus::timeout);
  EXPECT_EQ(walled.expansions, 0);
  const auto unbounded = search.search(map, {2, 2, 2}, {30, 10, 5}, GridExpansion::jps, 1e9, -1,
                                       GridHeuristic::column);
  EXPECT_EQ(unbounded.status, FrontEndStatus::no_path);
  EXPECT_EQ(unbounded.expansions, 0);
}

}  // namespace
}  // namespace mpb

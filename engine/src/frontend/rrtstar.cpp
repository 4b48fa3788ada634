#include "mpbench/frontend/rrtstar.hpp"

#include <exception>
#include <memory>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "ompl_support.hpp"

namespace mpb {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL's RRTstar, its own RNG seeded per plan, its tree optionally in a k-d tree (exact, as
// GNAT; RRTstar::setup keeps a structure set before it).
class SeededRrtStar : public ompl_support::Seeded<og::RRTstar> {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed, bool kd_tree)
      : Seeded(si, seed) {
    if (kd_tree)
      nn_ = std::make_shared<ompl_support::KdTreeNeighbors<Motion*>>(
          [](Motion* const& m) { return ompl_support::position(m->state); });
  }
};

}  // namespace

ParamSpecs RrtStarFrontEnd::param_specs() {
  return {
      {"range",
       3.0,
       0.1,
       20.0,
       "m; longest edge added per iteration (steering step; tuned)",
       false,
       {}},
      {"goal_bias",
       0.12,
       0.0,
       1.0,
       "share of samples drawn inside the goal ball (tuned)",
       false,
       {}},
      {"rewire_factor",
       1.8,
       1.0,
       4.0,
       "scales the rewiring neighbourhood above the asymptotic-optimality bound",
       false,
       {}},
      {"k_nearest",
       0,
       0,
       1,
       "1: rewire among the k nearest; 0: within a radius, at most range (tuned)",
       true,
       {}},
      {"delay_cc", 1, 0, 1, "1: sort neighbours by cost before collision checks", true, {}},
      {"informed_share",
       0.0,
       0.0,
       1.0,
       "share of position samples drawn from the geodesic informed set (0: uniform only)",
       false,
       {}},
      {"informed_factor",
       2.2,
       1.0,
       5.0,
       "the informed set: positions on paths up to this multiple of the shortest",
       false,
       {}},
      {"cost_threshold",
       0.0,
       0.0,
       10.0,
       "stop at the first path at most this multiple of the start-goal distance (the paper's "
       "stack: 1.8 with InformedRRT*); 0: improve for the whole budget",
       false,
       {}},
      {"nearest_neighbors",
       1,
       0,
       1,
       "the tree's nearest-neighbour structure, both exact: gnat (OMPL's default) or kd_tree (a "
       "k-d tree on positions, several times cheaper per query)",
       true,
       {"gnat", "kd_tree"}},
  };
}

RrtStarFrontEnd::RrtStarFrontEnd(const ParamValues& params)
    : range_(params.get("range")),
      goal_bias_(params.get("goal_bias")),
      rewire_factor_(params.get("rewire_factor")),
      k_nearest_(params.get_int("k_nearest") != 0),
      delay_cc_(params.get_int("delay_cc") != 0),
      informed_share_(params.get("informed_share")),
      informed_factor_(params.get("informed_factor")),
      cost_threshold_(params.get("cost_threshold")),
      kd_tree_(params.get_choice("nearest_neighbors") == "kd_tree") {
  ompl_support::silence_ompl();
}

FrontEndResult RrtStarFrontEnd::plan(const FrontEndRequest& request) {
  if (auto failed = check_request(request)) return *failed;
  const Stopwatch clock;
  FrontEndResult result;
  try {
    auto space = ompl_support::position_space(
        *request.map, ompl_support::local_seed(request.seed, 1),
        ompl_support::informed_set(request, informed_share_, informed_factor_), informed_share_);
    auto si = ompl_support::geometric_space_information(space, *request.map);
    // Path length. OMPL's default threshold of 0 is never "good enough": RRT* uses the whole
    // budget. With cost_threshold > 0 it stops at the first path no longer than that multiple
    // of the start-goal distance, as the paper's stack does (docs/frontends-sampling.md).
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    if (cost_threshold_ > 0)
      objective->setCostThreshold(
          ob::Cost(cost_threshold_ * (request.problem.goal - request.problem.start).norm()));
    auto pdef =
        ompl_support::make_problem(si, request, derive_seed(request.seed, 2), std::move(objective));

    auto planner =
        std::make_shared<SeededRrtStar>(si, ompl_support::local_seed(request.seed, 3), kd_tree_);
    planner->setRange(range_);
    planner->setGoalBias(goal_bias_);
    planner->setRewireFactor(rewire_factor_);
    planner->setKNearest(k_nearest_);
    planner->setDelayCC(delay_cc_);
    planner->setProblemDefinition(pdef);
    planner->setup();

    const SeededRrtStar* p = planner.get();
    planner->solve(ompl_support::make_termination(
        request.budget, clock, [p] { return static_cast<int64_t>(p->numIterations()); }));
    result.expansions = planner->numIterations();

    if (!pdef->hasExactSolution()) {
      result.status = FrontEndStatus::timeout;
      result.reason = "no path reached the goal region within the budget";
    } else {
      result.path = ompl_support::waypoints_to_goal(
          *pdef->getSolutionPath()->as<og::PathGeometric>(), request);
      result.status = FrontEndStatus::solved;
      result.length_m = path_length(result.path);
    }
    // Planning ends here; freeing the tree as the OMPL objects go out of scope is bookkeeping.
    result.time_ms = clock.elapsed_ms();
  } catch (const std::exception& e) {
    result = ompl_support::crash_result(e, clock);
  }
  return result;
}

}  // namespace mpb

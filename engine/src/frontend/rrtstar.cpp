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

using SeededRrtStar = ompl_support::Seeded<og::RRTstar>;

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
  };
}

RrtStarFrontEnd::RrtStarFrontEnd(const ParamValues& params)
    : range_(params.get("range")),
      goal_bias_(params.get("goal_bias")),
      rewire_factor_(params.get("rewire_factor")),
      k_nearest_(params.get_int("k_nearest") != 0),
      delay_cc_(params.get_int("delay_cc") != 0),
      informed_share_(params.get("informed_share")),
      informed_factor_(params.get("informed_factor")) {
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
    // Path length with OMPL's default threshold of 0 is never "good enough": RRT* uses the
    // whole budget, as in the paper.
    auto pdef =
        ompl_support::make_problem(si, request, derive_seed(request.seed, 2),
                                   std::make_shared<ob::PathLengthOptimizationObjective>(si));

    auto planner = std::make_shared<SeededRrtStar>(si, ompl_support::local_seed(request.seed, 3));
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

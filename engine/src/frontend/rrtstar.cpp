#include "mpbench/frontend/rrtstar.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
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

Eigen::Vector3d position(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

class VoxelValidityChecker : public ob::StateValidityChecker {
 public:
  VoxelValidityChecker(const ob::SpaceInformationPtr& si, const VoxelMap& map)
      : StateValidityChecker(si), map_(map) {}
  bool isValid(const ob::State* s) const override { return map_.free(position(s)); }

 private:
  const VoxelMap& map_;
};

// Exact voxel traversal instead of OMPL's default discretised checks: no thin wall is skipped.
class VoxelMotionValidator : public ob::MotionValidator {
 public:
  VoxelMotionValidator(const ob::SpaceInformationPtr& si, const VoxelMap& map)
      : MotionValidator(si), map_(map) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = map_.segment_free(position(a), position(b));
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    // Only RRT-Connect-style planners ask where a blocked motion stops; RRT* does not, so the
    // start of the motion is a correct (if conservative) answer.
    if (last_valid.first) si_->copyState(last_valid.first, a);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const VoxelMap& map_;
};

// The ball of radius `threshold` around the goal. Goal-biased samples are uniform in the ball
// (not the centre itself, which would stack zero-length edges onto one point).
class GoalBall : public ob::GoalSampleableRegion {
 public:
  GoalBall(const ob::SpaceInformationPtr& si, const Eigen::Vector3d& goal, double threshold,
           uint64_t seed)
      : GoalSampleableRegion(si), goal_(goal), rng_(seed) {
    setThreshold(threshold);
  }
  double distanceGoal(const ob::State* s) const override { return (position(s) - goal_).norm(); }
  void sampleGoal(ob::State* s) const override {
    Eigen::Vector3d d;
    do d = rng_.uniform_in_box(-Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());
    while (d.squaredNorm() > 1.0);
    const Eigen::Vector3d p = goal_ + getThreshold() * d;
    auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    for (int k = 0; k < 3; ++k) r->values[k] = p[k];
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned>::max(); }

 private:
  Eigen::Vector3d goal_;
  mutable Rng rng_;
};

// RRTstar whose own RNG (goal-bias draws) is seeded per plan.
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : RRTstar(si) {
    rng_.setLocalSeed(seed);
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
  const VoxelMap& map = *request.map;
  FrontEndResult result;
  try {
    auto space = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds bounds(3);
    const Eigen::Vector3d lo = map.origin(), hi = map.max_corner();
    for (int k = 0; k < 3; ++k) {
      bounds.setLow(k, lo[k]);
      bounds.setHigh(k, hi[k]);
    }
    space->setBounds(bounds);
    const auto sampler_seed = ompl_support::local_seed(request.seed, 1);
    const auto informed = ompl_support::informed_set(request, informed_share_, informed_factor_);
    const double informed_share = informed_share_;
    space->setStateSamplerAllocator(
        [sampler_seed, informed, informed_share](const ob::StateSpace* s) {
          return std::make_shared<ompl_support::InformedRealVectorSampler>(
              s, sampler_seed, informed, informed_share);
        });

    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<VoxelValidityChecker>(si, map));
    si->setMotionValidator(std::make_shared<VoxelMotionValidator>(si, map));
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::RealVectorStateSpace> start(space);
    for (int k = 0; k < 3; ++k) start[k] = request.problem.start[k];
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<GoalBall>(si, request.problem.goal, request.goal_threshold,
                                             derive_seed(request.seed, 2)));
    // Path length with OMPL's default threshold of 0 is never "good enough": RRT* uses the
    // whole budget, as in the paper.
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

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
      auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
      for (const ob::State* s : path->getStates()) result.path.push_back(position(s));
      // The tree ends somewhere in the goal ball; finish at the goal itself when the last leg
      // is free, so every front-end hands the corridor a path that ends where the problem does.
      if (map.segment_free(result.path.back(), request.problem.goal) &&
          result.path.back() != request.problem.goal)
        result.path.push_back(request.problem.goal);
      result.status = FrontEndStatus::solved;
      result.length_m = path_length(result.path);
    }
    // Planning ends here; freeing the tree as the OMPL objects go out of scope is bookkeeping.
    result.time_ms = clock.elapsed_ms();
  } catch (const std::exception& e) {
    result = FrontEndResult{};
    result.status = FrontEndStatus::crash;
    result.reason = std::string("OMPL: ") + e.what();
    result.time_ms = clock.elapsed_ms();
  }
  return result;
}

}  // namespace mpb

#include "mpbench/frontend/sst.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "ompl_support.hpp"

namespace mpb {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

// State layout: px py pz vx vy vz t. The elapsed time t rides along so that the minimum-time
// objective can read a motion's duration from its two end states (OMPL 1.5's SST prices a
// motion by its end states only); the metric ignores it.
constexpr int kDim = 7;
constexpr int kT = 6;

double* values(ob::State* s) {
  return s->as<ob::RealVectorStateSpace::StateType>()->values;
}
const double* values(const ob::State* s) {
  return s->as<ob::RealVectorStateSpace::StateType>()->values;
}
Eigen::Vector3d pos(const ob::State* s) {
  return Eigen::Vector3d(values(s));
}
Eigen::Vector3d vel(const ob::State* s) {
  return Eigen::Vector3d(values(s) + 3);
}
Eigen::Vector3d acc(const oc::Control* c) {
  return Eigen::Vector3d(c->as<oc::RealVectorControlSpace::ControlType>()->values);
}

// Position and velocity in one metric: sqrt(|dp|^2 + (w |dv|)^2), w in seconds. SST's selection
// and pruning radii are balls in this metric.
class DoubleIntegratorSpace : public ob::RealVectorStateSpace {
 public:
  explicit DoubleIntegratorSpace(double velocity_weight)
      : RealVectorStateSpace(kDim), w2_(velocity_weight * velocity_weight) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    const double* x = values(a);
    const double* y = values(b);
    double dp = 0, dv = 0;
    for (int k = 0; k < 3; ++k) {
      dp += (x[k] - y[k]) * (x[k] - y[k]);
      dv += (x[k + 3] - y[k + 3]) * (x[k + 3] - y[k + 3]);
    }
    return std::sqrt(dp + w2_ * dv);
  }

 private:
  double w2_;
};

// Exact double-integrator step (constant acceleration). The step's chord is checked with exact
// voxel traversal; a blocked chord marks the result invalid (t = NaN), so propagateWhileValid
// stops there. The parabola leaves its chord by at most a dt^2 / 8 (0.6 mm at 2 m/s^2 and
// 0.05 s), far inside the 0.3 m inflation.
void propagate(const VoxelMap& map, const ob::State* from, const oc::Control* control, double dt,
               ob::State* to) {
  const Eigen::Vector3d p = pos(from), v = vel(from), a = acc(control);
  const Eigen::Vector3d p1 = p + v * dt + 0.5 * a * dt * dt;
  const Eigen::Vector3d v1 = v + a * dt;
  double* out = values(to);
  for (int k = 0; k < 3; ++k) {
    out[k] = p1[k];
    out[k + 3] = v1[k];
  }
  out[kT] =
      map.segment_free(p, p1) ? values(from)[kT] + dt : std::numeric_limits<double>::quiet_NaN();
}

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const VoxelMap& map, double v_max)
      : StateValidityChecker(si), map_(map), v_max_(v_max) {}
  bool isValid(const ob::State* s) const override {
    return std::isfinite(values(s)[kT]) && vel(s).norm() <= v_max_ && map_.free(pos(s));
  }

 private:
  const VoxelMap& map_;
  double v_max_;
};

// Uniform in the ball ||a|| <= a_max (rejection from the box), so the bound holds as a norm,
// not just per axis, and no direction is favoured.
class BallControlSampler : public oc::ControlSampler {
 public:
  BallControlSampler(const oc::ControlSpace* space, double a_max, std::uint_fast32_t seed)
      : ControlSampler(space), a_max_(a_max) {
    rng_.setLocalSeed(seed);
  }
  void sample(oc::Control* control) override {
    double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    double n2;
    do {
      n2 = 0;
      for (int k = 0; k < 3; ++k) {
        u[k] = rng_.uniformReal(-1.0, 1.0);
        n2 += u[k] * u[k];
      }
    } while (n2 > 1.0);
    for (int k = 0; k < 3; ++k) u[k] *= a_max_;
  }

 private:
  double a_max_;
};

// The cost of a motion is its duration, read from the carried time coordinate.
class MinimumTime : public ob::OptimizationObjective {
 public:
  explicit MinimumTime(const ob::SpaceInformationPtr& si) : OptimizationObjective(si) {
    description_ = "minimum time";
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(values(b)[kT] - values(a)[kT]);
  }
};

// Goal: the position ball of goal_threshold, any velocity. Goal-biased samples (which only bias
// which tree node SST extends) are positions in the ball at rest.
class GoalBall : public ob::GoalSampleableRegion {
 public:
  GoalBall(const ob::SpaceInformationPtr& si, const Eigen::Vector3d& goal, double threshold,
           uint64_t seed)
      : GoalSampleableRegion(si), goal_(goal), rng_(seed) {
    setThreshold(threshold);
  }
  double distanceGoal(const ob::State* s) const override { return (pos(s) - goal_).norm(); }
  void sampleGoal(ob::State* s) const override {
    Eigen::Vector3d d;
    do d = rng_.uniform_in_box(-Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());
    while (d.squaredNorm() > 1.0);
    double* out = values(s);
    for (int k = 0; k < 3; ++k) {
      out[k] = goal_[k] + getThreshold() * d[k];
      out[k + 3] = 0;
    }
    out[kT] = 0;
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned>::max(); }

 private:
  Eigen::Vector3d goal_;
  mutable Rng rng_;
};

class SeededSst : public oc::SST {
 public:
  SeededSst(const oc::SpaceInformationPtr& si, std::uint_fast32_t seed) : SST(si) {
    rng_.setLocalSeed(seed);
  }
};

}  // namespace

ParamSpecs SstFrontEnd::param_specs() {
  return {
      {"goal_bias",
       0.1,
       0.0,
       1.0,
       "share of iterations that extend towards the goal ball",
       false,
       {}},
      {"selection_radius",
       10,
       0.5,
       200,
       "map voxels; SST picks the cheapest node within this radius of a sample",
       false,
       {}},
      {"pruning_radius",
       5,
       0.1,
       100,
       "map voxels; one witness keeps only the best node within this radius",
       false,
       {}},
      {"velocity_weight",
       0.1,
       0.0,
       5.0,
       "s; metric = sqrt(|dp|^2 + (w |dv|)^2), so 1 m/s counts as w metres",
       false,
       {}},
      {"step_size",
       0.05,
       0.005,
       0.5,
       "s; propagation step and spacing of the returned states",
       false,
       {}},
      {"min_steps", 2, 1, 1000, "shortest control duration, in steps", true, {}},
      {"max_steps", 40, 1, 1000, "longest control duration, in steps", true, {}},
  };
}

SstFrontEnd::SstFrontEnd(const ParamValues& params)
    : goal_bias_(params.get("goal_bias")),
      selection_radius_voxels_(params.get("selection_radius")),
      pruning_radius_voxels_(params.get("pruning_radius")),
      velocity_weight_(params.get("velocity_weight")),
      step_size_(params.get("step_size")),
      min_steps_(params.get_int("min_steps")),
      max_steps_(params.get_int("max_steps")) {
  ompl_support::silence_ompl();
}

FrontEndResult SstFrontEnd::plan(const FrontEndRequest& request) {
  if (auto failed = check_request(request)) return *failed;
  const Stopwatch clock;
  FrontEndResult result;
  if (min_steps_ > max_steps_) {
    result.status = FrontEndStatus::invalid_input;
    result.reason = "sst: min_steps must not exceed max_steps";
    return result;
  }
  const VoxelMap& map = *request.map;
  const RobotLimits& limits = request.limits;
  try {
    auto space = std::make_shared<DoubleIntegratorSpace>(velocity_weight_);
    ob::RealVectorBounds bounds(kDim);
    for (int k = 0; k < 3; ++k) {
      bounds.setLow(k, map.origin()[k]);
      bounds.setHigh(k, map.max_corner()[k]);
      bounds.setLow(k + 3, -limits.v_max);
      bounds.setHigh(k + 3, limits.v_max);
    }
    bounds.setLow(kT, 0);
    bounds.setHigh(kT, 1e6);  // never binding; sampled values are ignored by the metric
    space->setBounds(bounds);
    const auto state_seed = ompl_support::local_seed(request.seed, 11);
    space->setStateSamplerAllocator([state_seed](const ob::StateSpace* s) {
      return std::make_shared<ompl_support::SeededRealVectorSampler>(s, state_seed);
    });

    auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 3);
    ob::RealVectorBounds control_bounds(3);
    control_bounds.setLow(-limits.a_max);
    control_bounds.setHigh(limits.a_max);
    controls->setBounds(control_bounds);
    const auto control_seed = ompl_support::local_seed(request.seed, 12);
    const double a_max = limits.a_max;
    controls->setControlSamplerAllocator([a_max, control_seed](const oc::ControlSpace* c) {
      return std::make_shared<BallControlSampler>(c, a_max, control_seed);
    });

    auto si = std::make_shared<oc::SpaceInformation>(space, controls);
    si->setStateValidityChecker(std::make_shared<Validity>(si, map, limits.v_max));
    si->setStatePropagator([&map](const ob::State* from, const oc::Control* c, double dt,
                                  ob::State* to) { propagate(map, from, c, dt, to); });
    si->setPropagationStepSize(step_size_);
    si->setMinMaxControlDuration(min_steps_, max_steps_);
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    for (int k = 0; k < 3; ++k) {
      start[k] = request.problem.start[k];
      start[k + 3] = 0;
    }
    start[kT] = 0;
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<GoalBall>(si, request.problem.goal, request.goal_threshold,
                                             derive_seed(request.seed, 13)));
    pdef->setOptimizationObjective(std::make_shared<MinimumTime>(si));

    auto planner = std::make_shared<SeededSst>(si, ompl_support::local_seed(request.seed, 14));
    planner->setGoalBias(goal_bias_);
    planner->setSelectionRadius(selection_radius_voxels_ * map.resolution());
    planner->setPruningRadius(pruning_radius_voxels_ * map.resolution());
    planner->setProblemDefinition(pdef);
    planner->setup();

    // SST evaluates the condition once per iteration, so counting evaluations counts iterations.
    auto evaluations = std::make_shared<int64_t>(0);
    const auto inner =
        ompl_support::make_termination(request.budget, [evaluations] { return *evaluations - 1; });
    planner->solve(ob::PlannerTerminationCondition([evaluations, inner] {
      ++*evaluations;
      return inner.eval();
    }));
    result.expansions = std::max<int64_t>(*evaluations - 1, 0);

    if (!pdef->hasExactSolution()) {
      result.status = FrontEndStatus::timeout;
      result.reason = "no trajectory reached the goal region within the budget";
    } else {
      auto* path = pdef->getSolutionPath()->as<oc::PathControl>();
      const auto& states = path->getStates();
      const auto& ctrl = path->getControls();
      const auto& durations = path->getControlDurations();
      // Re-run the propagator step by step, exactly as planning did, so every returned position
      // is one whose chord was collision-checked.
      ob::State* x = si->allocState();
      ob::State* next = si->allocState();
      si->copyState(x, states.front());
      for (size_t i = 0; i < ctrl.size(); ++i) {
        const int steps = static_cast<int>(std::lround(durations[i] / step_size_));
        for (int k = 0; k < steps; ++k) {
          result.states.push_back({values(x)[kT], pos(x), vel(x), acc(ctrl[i])});
          propagate(map, x, ctrl[i], step_size_, next);
          si->copyState(x, next);
        }
      }
      const Eigen::Vector3d last_a = ctrl.empty() ? Eigen::Vector3d::Zero() : acc(ctrl.back());
      result.states.push_back({values(x)[kT], pos(x), vel(x), last_a});
      si->freeState(x);
      si->freeState(next);
      for (const TimedState& s : result.states) result.path.push_back(s.p);
      result.duration_s = result.states.back().t;
      result.length_m = path_length(result.path);
      result.status = FrontEndStatus::solved;
    }
  } catch (const std::exception& e) {
    result = FrontEndResult{};
    result.status = FrontEndStatus::crash;
    result.reason = std::string("OMPL: ") + e.what();
  }
  result.time_ms = clock.elapsed_ms();
  return result;
}

}  // namespace mpb

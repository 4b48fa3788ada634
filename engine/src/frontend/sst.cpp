#include "mpbench/frontend/sst.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/frontend/state_box.hpp"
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
const double* control_values(const oc::Control* c) {
  return c->as<oc::RealVectorControlSpace::ControlType>()->values;
}

// What a control means.
// - acceleration (the paper's): a held acceleration, sampled uniformly in ||a|| <= a_max.
// - steer: (x, y, z, s), a position to fly towards at up to s v_max (s in [0, 1]). Each step
//   aims at the set-point velocity v* = d min(s v_max, |d| / 1 s) / |d|, d = target - p, and
//   approaches it as fast as ||a|| <= a_max allows: a = (v* - v) / h, scaled down to a_max.
//   Still a double integrator with a constant acceleration per step; v moves along the segment
//   towards v*, so ||v|| <= v_max holds throughout. The control sampler aims at the state SST
//   has just sampled (what OMPL's SST comment asks of its control sampler: "a random control
//   that attempts to go towards the random state"), at a random speed share, so an extension
//   heads for its sample as in RRT instead of a random walk in velocity.
enum class SstControl { acceleration, steer };

Eigen::Vector3d applied_acceleration(SstControl mode, const Eigen::Vector3d& p,
                                     const Eigen::Vector3d& v, const double* u, double h,
                                     double v_max, double a_max) {
  if (mode == SstControl::acceleration) return Eigen::Vector3d(u);
  const Eigen::Vector3d d = Eigen::Vector3d(u) - p;
  const double n = d.norm();
  const Eigen::Vector3d target_v =
      n > 1e-12 ? Eigen::Vector3d(d * (std::min(u[3] * v_max, n) / n)) : Eigen::Vector3d::Zero();
  Eigen::Vector3d a = (target_v - v) / h;
  const double m = a.norm();
  if (m > a_max) a *= a_max / m;
  return a;
}

// The position of the state SST sampled last in this iteration (uniformly, from the informed
// set or in the goal ball), for the steering control sampler.
struct LastSample {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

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
// voxel traversal, and the parabola itself against the state box (StateBox: inside the side
// faces and the ceiling by the face margin); either failing marks the result invalid (t = NaN),
// so propagateWhileValid stops there. The parabola leaves its chord by at most a dt^2 / 8
// (0.6 mm at 2 m/s^2 and 0.05 s), far inside the 0.3 m inflation.
struct Dynamics {
  SstControl mode;
  double v_max, a_max;
  Eigen::Vector3d acceleration(const ob::State* s, const oc::Control* c, double h) const {
    return applied_acceleration(mode, pos(s), vel(s), control_values(c), h, v_max, a_max);
  }
};

void propagate(const VoxelMap& map, const StateBox& box, const Dynamics& dynamics,
               const ob::State* from, const oc::Control* control, double dt, ob::State* to) {
  const Eigen::Vector3d p = pos(from), v = vel(from);
  const Eigen::Vector3d a = dynamics.acceleration(from, control, dt);
  const Eigen::Vector3d p1 = p + v * dt + 0.5 * a * dt * dt;
  const Eigen::Vector3d v1 = v + a * dt;
  double* out = values(to);
  for (int k = 0; k < 3; ++k) {
    out[k] = p1[k];
    out[k + 3] = v1[k];
  }
  const bool valid =
      box.contains_motion(p, v, a, Eigen::Vector3d::Zero(), dt) && map.segment_free(p, p1);
  out[kT] = valid ? values(from)[kT] + dt : std::numeric_limits<double>::quiet_NaN();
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

// acceleration: uniform in the ball ||a|| <= a_max (rejection from the box), so the bound holds
// as a norm and no direction is favoured. steer: towards the last sample, speed share uniform.
class SstControlSampler : public oc::ControlSampler {
 public:
  SstControlSampler(const oc::ControlSpace* space, SstControl mode, double a_max,
                    std::shared_ptr<const LastSample> last, std::uint_fast32_t seed)
      : ControlSampler(space), mode_(mode), a_max_(a_max), last_(std::move(last)) {
    rng_.setLocalSeed(seed);
  }
  void sample(oc::Control* control) override {
    double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    if (mode_ == SstControl::steer) {
      for (int k = 0; k < 3; ++k) u[k] = last_->p[k];
      u[3] = rng_.uniform01();
      return;
    }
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
  SstControl mode_;
  double a_max_;
  std::shared_ptr<const LastSample> last_;
};

// The state sampler (uniform, or from the informed set) that also notes its sample for the
// steering control sampler.
class NotingSampler : public ompl_support::InformedRealVectorSampler {
 public:
  NotingSampler(const ob::StateSpace* space, std::uint_fast32_t seed,
                std::shared_ptr<const GeodesicInformedSet> set, double share,
                std::shared_ptr<LastSample> last)
      : InformedRealVectorSampler(space, seed, std::move(set), share), last_(std::move(last)) {}
  void sampleUniform(ob::State* state) override {
    InformedRealVectorSampler::sampleUniform(state);
    last_->p = pos(state);
  }

 private:
  std::shared_ptr<LastSample> last_;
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

using SeededSst = ompl_support::Seeded<oc::SST>;

}  // namespace

ParamSpecs SstFrontEnd::param_specs() {
  return {
      {"goal_bias",
       0.09,
       0.0,
       1.0,
       "share of iterations that extend towards the goal ball",
       false,
       {}},
      {"selection_radius",
       15,
       0.5,
       200,
       "map voxels; SST picks the cheapest node within this radius of a sample",
       false,
       {}},
      {"pruning_radius",
       6.1,
       0.1,
       100,
       "map voxels; one witness keeps only the best node within this radius",
       false,
       {}},
      {"velocity_weight",
       0.41,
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
      {"min_steps", 18, 1, 1000, "shortest control duration, in steps", true, {}},
      {"max_steps", 65, 1, 1000, "longest control duration, in steps", true, {}},
      {"informed_share",
       0.0,
       0.0,
       1.0,
       "share of position samples drawn from the geodesic informed set (0: uniform only)",
       false,
       {}},
      {"informed_factor",
       1.9,
       1.0,
       5.0,
       "the informed set: positions on paths up to this multiple of the shortest",
       false,
       {}},
      {"control",
       1,
       0,
       1,
       "acceleration: a held acceleration, ||a|| <= a_max (the paper's); steer: fly towards the "
       "sampled state at a random speed share, ||a|| <= a_max",
       true,
       {"acceleration", "steer"}},
      face_margin_param(),
  };
}

SstFrontEnd::SstFrontEnd(const ParamValues& params)
    : goal_bias_(params.get("goal_bias")),
      selection_radius_voxels_(params.get("selection_radius")),
      pruning_radius_voxels_(params.get("pruning_radius")),
      velocity_weight_(params.get("velocity_weight")),
      step_size_(params.get("step_size")),
      min_steps_(params.get_int("min_steps")),
      max_steps_(params.get_int("max_steps")),
      steer_(params.get_choice("control") == "steer"),
      informed_share_(params.get("informed_share")),
      informed_factor_(params.get("informed_factor")),
      face_margin_(params.get("face_margin")) {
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
    // Positions are sampled in the whole map box, states must stay in the state box: sampling
    // only inside the box cost 2.3 % of SST's successes at a fixed iteration budget
    // (docs/frontends.md, "The kinodynamic state box"), keeping the margin in propagation alone
    // costs nothing measurable.
    const StateBox box = kinodynamic_state_box(map, face_margin_, request.problem);
    ob::RealVectorBounds bounds(kDim);
    ompl_support::set_map_bounds(bounds, map);
    for (int k = 0; k < 3; ++k) {
      bounds.setLow(k + 3, -limits.v_max);
      bounds.setHigh(k + 3, limits.v_max);
    }
    bounds.setLow(kT, 0);
    bounds.setHigh(kT, 1e6);  // never binding; sampled values are ignored by the metric
    space->setBounds(bounds);
    const auto state_seed = ompl_support::local_seed(request.seed, 11);
    const auto informed = ompl_support::informed_set(request, informed_share_, informed_factor_);
    const double informed_share = informed_share_;
    auto last = std::make_shared<LastSample>();
    space->setStateSamplerAllocator(
        [state_seed, informed, informed_share, last](const ob::StateSpace* s) {
          return std::make_shared<NotingSampler>(s, state_seed, informed, informed_share, last);
        });

    const SstControl mode = steer_ ? SstControl::steer : SstControl::acceleration;
    const Dynamics dynamics{mode, limits.v_max, limits.a_max};
    const unsigned control_dims = steer_ ? 4 : 3;
    auto controls = std::make_shared<oc::RealVectorControlSpace>(space, control_dims);
    ob::RealVectorBounds control_bounds(control_dims);
    for (unsigned k = 0; k < 3; ++k) {
      control_bounds.setLow(k, steer_ ? map.origin()[k] : -limits.a_max);
      control_bounds.setHigh(k, steer_ ? map.max_corner()[k] : limits.a_max);
    }
    if (steer_) {
      control_bounds.setLow(3, 0.0);
      control_bounds.setHigh(3, 1.0);
    }
    controls->setBounds(control_bounds);
    const auto control_seed = ompl_support::local_seed(request.seed, 12);
    const double a_max = limits.a_max;
    controls->setControlSamplerAllocator(
        [mode, a_max, last, control_seed](const oc::ControlSpace* c) {
          return std::make_shared<SstControlSampler>(c, mode, a_max, last, control_seed);
        });

    auto si = std::make_shared<oc::SpaceInformation>(space, controls);
    si->setStateValidityChecker(std::make_shared<Validity>(si, map, limits.v_max));
    si->setStatePropagator(
        [&map, box, dynamics](const ob::State* from, const oc::Control* c, double dt,
                              ob::State* to) { propagate(map, box, dynamics, from, c, dt, to); });
    si->setPropagationStepSize(step_size_);
    si->setMinMaxControlDuration(min_steps_, max_steps_);
    si->setup();

    // Goal: the position ball of goal_threshold, any velocity. Goal-biased samples (which only
    // bias which tree node SST extends) are positions in the ball at rest, noted for steering.
    auto pdef = ompl_support::make_problem(si, request, derive_seed(request.seed, 13),
                                           std::make_shared<MinimumTime>(si), [last](ob::State* s) {
                                             double* out = values(s);
                                             for (int k = 3; k < kDim; ++k) out[k] = 0;
                                             last->p = pos(s);
                                           });

    auto planner = std::make_shared<SeededSst>(si, ompl_support::local_seed(request.seed, 14));
    planner->setGoalBias(goal_bias_);
    planner->setSelectionRadius(selection_radius_voxels_ * map.resolution());
    planner->setPruningRadius(pruning_radius_voxels_ * map.resolution());
    planner->setProblemDefinition(pdef);
    planner->setup();

    // SST evaluates the condition once per iteration, so counting evaluations counts iterations.
    auto evaluations = std::make_shared<int64_t>(0);
    const auto inner = ompl_support::make_termination(request.budget, clock,
                                                      [evaluations] { return *evaluations - 1; });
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
          const Eigen::Vector3d a = dynamics.acceleration(x, ctrl[i], step_size_);
          result.states.push_back({values(x)[kT], pos(x), vel(x), a});
          propagate(map, box, dynamics, x, ctrl[i], step_size_, next);
          si->copyState(x, next);
        }
      }
      const Eigen::Vector3d last_a = ctrl.empty()
                                         ? Eigen::Vector3d::Zero()
                                         : dynamics.acceleration(x, ctrl.back(), step_size_);
      result.states.push_back({values(x)[kT], pos(x), vel(x), last_a});
      si->freeState(x);
      si->freeState(next);
      for (const TimedState& s : result.states) result.path.push_back(s.p);
      result.duration_s = result.states.back().t;
      result.length_m = path_length(result.path);
      result.status = FrontEndStatus::solved;
    }
    // Planning ends here; freeing the tree (tens of thousands of motions) as the OMPL objects
    // go out of scope is bookkeeping, not planning time.
    result.time_ms = clock.elapsed_ms();
  } catch (const std::exception& e) {
    result = ompl_support::crash_result(e, clock);
  }
  return result;
}

}  // namespace mpb

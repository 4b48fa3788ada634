#pragma once
// Private glue between mpbench and OMPL, shared by the RRT* and SST front-ends. It includes OMPL,
// so only .cpp files of this folder may include it (OMPL stays private to mpbench_frontend).
//
// Determinism with many threads planning at once: ompl::RNG::setSeed is process-global and
// may be called only once, so it is never used. Instead every RNG that influences a plan is
// reseeded per plan with RNG::setLocalSeed, with seeds derived from the request seed:
//   - the planner's own rng_ (goal bias, SST's control duration) via a thin subclass,
//   - the state sampler via the state space's sampler allocator (SeededRealVectorSampler),
//   - SST's control sampler via the control space's sampler allocator,
//   - goal-region samples via an mpb::Rng owned by the goal.
// Nearest-neighbour structures (GNAT) draw their own unseeded pivots, but their queries are
// exact, so the tree does not depend on them. The remaining global, OMPL's log handler, is set
// once (std::call_once) to "no output", which OMPL guards with a mutex.
#include <cstdint>
#include <functional>
#include <memory>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "mpbench/core/stopwatch.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/geodesic_informed_set.hpp"

namespace mpb::ompl_support {

// Sets OMPL's console output to nothing, once per process: kernels print nothing.
void silence_ompl();

// A non-zero 32-bit OMPL seed for stream `stream` of the request seed.
std::uint_fast32_t local_seed(uint64_t seed, uint64_t stream);

// Stops on the wall-clock budget counted from `plan_started` (the plan's own clock, so building
// the informed set and setting OMPL up are paid from the budget, as in every other front-end),
// or, when budget.iterations is set, after that many iterations as counted by `iterations` (and
// then not on time, so the plan is reproducible bit for bit).
ompl::base::PlannerTerminationCondition make_termination(const Budget& budget,
                                                         const Stopwatch& plan_started,
                                                         std::function<int64_t()> iterations);

// Uniform samples in the bounds of a RealVectorStateSpace, from a locally seeded RNG.
class SeededRealVectorSampler : public ompl::base::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ompl::base::StateSpace* space, std::uint_fast32_t seed)
      : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// The geodesic informed set of the request (its cubes GeodesicInformedSet::kCell), or nothing
// when no sample is drawn from it (share 0), so that uniform sampling pays nothing for it.
std::shared_ptr<const GeodesicInformedSet> informed_set(const FrontEndRequest& request,
                                                        double share, double factor);

// Uniform samples, except that with probability `share` the first three coordinates (the
// position) are redrawn from the geodesic informed set (docs/frontends-sampling.md). A set that
// yields no point in its tries leaves the uniform sample.
class InformedRealVectorSampler : public SeededRealVectorSampler {
 public:
  InformedRealVectorSampler(const ompl::base::StateSpace* space, std::uint_fast32_t seed,
                            std::shared_ptr<const GeodesicInformedSet> set, double share)
      : SeededRealVectorSampler(space, seed), set_(std::move(set)), share_(share) {}
  void sampleUniform(ompl::base::State* state) override {
    SeededRealVectorSampler::sampleUniform(state);
    if (!set_ || rng_.uniform01() >= share_) return;
    if (auto p = set_->sample([this] { return rng_.uniform01(); })) {
      double* v = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
      for (int k = 0; k < 3; ++k) v[k] = (*p)[k];
    }
  }

 private:
  std::shared_ptr<const GeodesicInformedSet> set_;
  double share_;
};

}  // namespace mpb::ompl_support

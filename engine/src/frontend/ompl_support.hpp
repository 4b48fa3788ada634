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

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "mpbench/frontend/frontend.hpp"

namespace mpb::ompl_support {

// Sets OMPL's console output to nothing, once per process: kernels print nothing.
void silence_ompl();

// A non-zero 32-bit OMPL seed for stream `stream` of the request seed.
std::uint_fast32_t local_seed(uint64_t seed, uint64_t stream);

// Stops on the wall-clock budget, or, when budget.iterations is set, after that many iterations
// as counted by `iterations` (and then not on time, so the plan is reproducible bit for bit).
ompl::base::PlannerTerminationCondition make_termination(const Budget& budget,
                                                         std::function<int64_t()> iterations);

// Uniform samples in the bounds of a RealVectorStateSpace, from a locally seeded RNG.
class SeededRealVectorSampler : public ompl::base::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ompl::base::StateSpace* space, std::uint_fast32_t seed)
      : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

}  // namespace mpb::ompl_support

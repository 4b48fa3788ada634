#pragma once
// Private glue between mpbench and OMPL, shared by the RRT*, SST and "ompl:" front-ends: the
// pieces every one of them sets up the same way (map bounds, voxel checks, the goal ball, the
// start state, seeded RNGs, the termination condition, the path and crash results), one
// function or class per job. It includes OMPL, so only .cpp files of this folder may include it
// (OMPL stays private to mpbench_frontend).
//
// Determinism with many threads planning at once: ompl::RNG::setSeed is process-global and
// may be called only once, so it is never used. Instead every RNG that influences a plan is
// reseeded per plan with RNG::setLocalSeed, with seeds derived from the request seed:
//   - the planner's own rng_ (goal bias, SST's control duration) via Seeded<Planner>,
//   - the state sampler via the state space's sampler allocator (SeededRealVectorSampler),
//   - SST's control sampler via the control space's sampler allocator,
//   - goal-region samples via an mpb::Rng owned by the goal.
// Nearest-neighbour structures (GNAT) draw their own unseeded pivots, but their queries are
// exact, so the tree does not depend on them. The remaining global, OMPL's log handler, is set
// once (std::call_once) to "no output", which OMPL guards with a mutex.
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/geodesic_informed_set.hpp"
#include "mpbench/frontend/position_kd_tree.hpp"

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

// The position of a state: the first three coordinates of a RealVectorStateSpace state (every
// state space here puts the position first).
Eigen::Vector3d position(const ompl::base::State* s);

// Sets the first three bounds to the map's box.
void set_map_bounds(ompl::base::RealVectorBounds& bounds, const VoxelMap& map);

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
// yields no point in its tries leaves the uniform sample. Without a set it draws exactly what
// SeededRealVectorSampler draws. Counts every draw (uniform, near, Gaussian) into `draws` when
// given: the lazy and batch planners sample many states before or without any check, so the
// "ompl:" planners count draws as work.
class InformedRealVectorSampler : public SeededRealVectorSampler {
 public:
  InformedRealVectorSampler(const ompl::base::StateSpace* space, std::uint_fast32_t seed,
                            std::shared_ptr<const GeodesicInformedSet> set, double share,
                            std::atomic<int64_t>* draws = nullptr)
      : SeededRealVectorSampler(space, seed), set_(std::move(set)), share_(share), draws_(draws) {}
  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean,
                      double stdDev) override;

 private:
  void count() const {
    if (draws_) draws_->fetch_add(1, std::memory_order_relaxed);
  }
  std::shared_ptr<const GeodesicInformedSet> set_;
  double share_;
  std::atomic<int64_t>* draws_;
};

// R^3 bounded by the map's box, sampled by InformedRealVectorSamplers (no set: uniform) seeded
// with `sampler_seed`. With `stream_per_sampler`, only the first sampler allocated gets that seed
// and the n-th a stream derived from it, so a planner that allocates several samplers (PRM,
// BIT*, a valid-state sampler beside a plain one) gets independent, reproducible sequences
// (RRT* and SST keep one seed for all, which their tuned results were measured with). Draws
// count into `draws` when given.
std::shared_ptr<ompl::base::RealVectorStateSpace> position_space(
    const VoxelMap& map, std::uint_fast32_t sampler_seed,
    std::shared_ptr<const GeodesicInformedSet> informed = nullptr, double informed_share = 0,
    std::atomic<int64_t>* draws = nullptr, bool stream_per_sampler = false);

// A state is valid when its position's voxel is free on the inflated map. Counts each check
// into `checks` when given (the iteration unit of the "ompl:" planners).
class VoxelStateChecker : public ompl::base::StateValidityChecker {
 public:
  VoxelStateChecker(const ompl::base::SpaceInformationPtr& si, const VoxelMap& map,
                    std::atomic<int64_t>* checks = nullptr)
      : StateValidityChecker(si), map_(map), checks_(checks) {}
  bool isValid(const ompl::base::State* s) const override;

 private:
  const VoxelMap& map_;
  std::atomic<int64_t>* checks_;
};

// A motion is valid when the exact voxel traversal of its segment is free: no discretised checks
// that could skip a thin wall. Counts each check into `checks` when given.
class VoxelSegmentValidator : public ompl::base::MotionValidator {
 public:
  VoxelSegmentValidator(const ompl::base::SpaceInformationPtr& si, const VoxelMap& map,
                        std::atomic<int64_t>* checks = nullptr)
      : MotionValidator(si), map_(map), checks_(checks) {}
  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b) const override;
  // For planners that keep the free part of a blocked motion (RRT-Connect, KPIECE, SBL, ...): the
  // last free point, found by bisection on the exact segment check to 1/1024 of the motion.
  // (RRT* never asks.)
  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  const VoxelMap& map_;
  std::atomic<int64_t>* checks_;
};

// Space information for geometric planning on `map`: the voxel checks above (counting into
// `checks` when given), set up and ready for a problem definition.
ompl::base::SpaceInformationPtr geometric_space_information(
    const std::shared_ptr<ompl::base::RealVectorStateSpace>& space, const VoxelMap& map,
    std::atomic<int64_t>* checks = nullptr);

// The ball of radius `threshold` around the goal position (any other coordinates). Goal samples
// are positions uniform in the ball (not the centre itself, which would stack zero-length edges
// onto one point), drawn from a seeded mpb::Rng under a mutex (PRM-style planners sample goals
// from their solution thread); `complete`, when given, then fills the other coordinates of the
// sample (SST: at rest) and may note it.
class GoalBall : public ompl::base::GoalSampleableRegion {
 public:
  using Complete = std::function<void(ompl::base::State*)>;
  GoalBall(const ompl::base::SpaceInformationPtr& si, const Eigen::Vector3d& goal, double threshold,
           uint64_t seed, Complete complete = nullptr);
  double distanceGoal(const ompl::base::State* s) const override;
  void sampleGoal(ompl::base::State* s) const override;
  unsigned int maxSampleCount() const override;
  // How many goal states a planner may draw through OMPL's PlannerInputStates (default: no
  // limit). Planners that keep every goal state they are offered (BIT*, AIT*, FMT, the PRMs, and
  // OMPL's path-length informed sampler, which allocates one per sample) loop until this count,
  // so they need a finite one.
  void set_max_sample_count(unsigned count) { max_samples_ = count; }
  // Draw goal states from the free part of the ball: up to kFreeTries draws, then the centre
  // (the problem's goal, free by check_request). OMPL's PlannerInputStates stops handing out goal
  // states at the first invalid draw, and FMT then dereferences a goal it never got (SIGSEGV in
  // FMT::expandTreeFromNode), so the "ompl:" planners get only valid goal states.
  void set_free_samples_only(bool on) { free_only_ = on; }
  static constexpr int kFreeTries = 100;
  const Eigen::Vector3d& centre() const { return goal_; }

 private:
  Eigen::Vector3d goal_;
  unsigned max_samples_ = std::numeric_limits<unsigned>::max();
  bool free_only_ = false;
  Complete complete_;
  mutable std::mutex mutex_;
  mutable Rng rng_;
};

// The problem: start at the request's start position (every other coordinate 0: at rest, time
// 0), the goal ball of the request's goal_threshold with samples seeded from `goal_seed`, and
// `objective`.
ompl::base::ProblemDefinitionPtr make_problem(const ompl::base::SpaceInformationPtr& si,
                                              const FrontEndRequest& request, uint64_t goal_seed,
                                              ompl::base::OptimizationObjectivePtr objective,
                                              GoalBall::Complete complete_goal = nullptr);

// An OMPL planner whose own RNG (goal-bias draws, SST's control durations, KPIECE's cell
// choice, ...) is seeded per plan. Planners without an rng_ member (RRTConnect, PRM, FMT, ...)
// draw only from their samplers, which the state space seeds.
template <typename Planner>
class Seeded : public Planner {
 public:
  template <typename SpaceInformationPtr>
  Seeded(const SpaceInformationPtr& si, std::uint_fast32_t seed) : Planner(si) {
    if constexpr (requires(Seeded & p) { p.rng_.setLocalSeed(seed); })
      this->rng_.setLocalSeed(seed);
  }
};

// OMPL's nearest-neighbour interface over a PositionKdTree of the items' positions: exact
// Euclidean neighbours, for planners whose distance is the Euclidean distance of the positions
// (RRT* in R^3), in place of OMPL's default GNAT (docs/frontends-sampling.md).
template <typename T>
class KdTreeNeighbors : public ompl::NearestNeighbors<T> {
 public:
  using PositionOf = std::function<Eigen::Vector3d(const T&)>;
  explicit KdTreeNeighbors(PositionOf position_of) : position_of_(std::move(position_of)) {}
  bool reportsSortedResults() const override { return true; }
  void clear() override { tree_.clear(); }
  void add(const T& item) override { tree_.add(item, position_of_(item)); }
  bool remove(const T& item) override { return tree_.remove(item); }
  T nearest(const T& item) const override {
    const T* found = tree_.nearest(position_of_(item));
    if (!found) throw ompl::Exception("no elements in the nearest-neighbour structure");
    return *found;
  }
  void nearestK(const T& item, std::size_t k, std::vector<T>& out) const override {
    tree_.nearest_k(position_of_(item), k, out);
  }
  void nearestR(const T& item, double radius, std::vector<T>& out) const override {
    tree_.nearest_r(position_of_(item), radius, out);
  }
  std::size_t size() const override { return tree_.size(); }
  void list(std::vector<T>& out) const override { tree_.list(out); }

 private:
  PositionOf position_of_;
  PositionKdTree<T> tree_;
};

// The waypoints of a geometric solution. The tree ends somewhere in the goal ball; the path
// finishes at the goal itself when that last leg is free, so every front-end hands the corridor
// a path that ends where the problem does.
std::vector<Eigen::Vector3d> waypoints_to_goal(const ompl::geometric::PathGeometric& path,
                                               const FrontEndRequest& request);

// What a plan returns when OMPL threw: status crash with OMPL's message, the time so far.
FrontEndResult crash_result(const std::exception& e, const Stopwatch& clock);

}  // namespace mpb::ompl_support

#include "ompl_geometric_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/spaces/RealVectorStateProjections.h>
#include <ompl/util/ProlateHyperspheroid.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_support.hpp"

namespace mpb::ompl_geometric {

namespace ob = ompl::base;

namespace {

// Tries per informed draw when the planner allows more. BIT*, ABIT* and AIT* ask for
// UINT_MAX; the sampler runs inside their batch loops, where the termination condition is not
// checked, so a bounded number of tries (OMPL's own default for RRT*'s
// number_sampling_attempts) keeps each call bounded. A call that finds nothing returns false,
// which every planner handles.
constexpr unsigned kMaxTries = 100;

// Uniform samples from the states whose heuristic path (straight to them from the start, then
// straight to the goal ball) is shorter than a cost: the informed set of path length for a ball
// goal. That set is {x : |x - s| + max(0, |x - g| - r) < c}, which lies inside the prolate
// spheroid with foci s and g and transverse diameter c + r; draws come from that spheroid (or
// from the map box while the spheroid is the larger) and are kept when their heuristic cost is
// below c and they lie in the box.
//
// OMPL's PathLengthDirectInfSampler does not fit this goal: it builds one spheroid per goal
// *state*, asking the goal for maxSampleCount() states, which for a continuous ball is unbounded
// (it allocated until the process was killed: the 92 s of system time InformedRRT* spent), and
// a finite set of goal points is not a superset of the informed set of a ball. It also draws
// from an RNG that cannot be seeded from outside.
class BallInformedSampler : public ob::InformedSampler {
 public:
  BallInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls,
                      std::uint_fast32_t seed, std::atomic<int64_t>& draws)
      : InformedSampler(pdef, max_calls),
        tries_(std::clamp(max_calls, 1u, kMaxTries)),
        base_(space_->allocStateSampler()),
        bounds_(space_->as<ob::RealVectorStateSpace>()->getBounds()),
        draws_(draws) {
    rng_.setLocalSeed(seed);
    const auto* goal = pdef->getGoal()->as<ompl_support::GoalBall>();
    const Eigen::Vector3d s = ompl_support::position(pdef->getStartState(0));
    const Eigen::Vector3d g = goal->centre();
    radius_ = goal->getThreshold();
    phs_ = std::make_shared<ompl::ProlateHyperspheroid>(3, s.data(), g.data());
  }

  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override {
    return sample(state, nullptr, max_cost);
  }
  bool sampleUniform(ob::State* state, const ob::Cost& min_cost,
                     const ob::Cost& max_cost) override {
    return sample(state, &min_cost, max_cost);
  }
  bool hasInformedMeasure() const override { return true; }
  double getInformedMeasure(const ob::Cost& cost) const override {
    if (!std::isfinite(cost.value())) return space_->getMeasure();
    const double diameter = cost.value() + radius_;
    if (diameter <= phs_->getMinTransverseDiameter()) return 0.0;
    return std::min(space_->getMeasure(), phs_->getPhsMeasure(diameter));
  }

 private:
  bool inside_bounds(const double* v) const {
    for (int k = 0; k < 3; ++k)
      if (v[k] < bounds_.low[k] || v[k] > bounds_.high[k]) return false;
    return true;
  }

  bool sample(ob::State* state, const ob::Cost* min_cost, const ob::Cost& max_cost) {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const bool bounded = std::isfinite(max_cost.value());
    const double diameter = max_cost.value() + radius_;
    if (bounded && diameter <= phs_->getMinTransverseDiameter()) return false;  // empty set
    // Draw from whichever of the spheroid and the box is smaller.
    const bool from_spheroid = bounded && phs_->getPhsMeasure(diameter) < space_->getMeasure();
    if (from_spheroid) phs_->setTransverseDiameter(diameter);
    for (unsigned t = 0; t < tries_; ++t) {
      if (from_spheroid) {
        draws_.fetch_add(1, std::memory_order_relaxed);
        rng_.uniformProlateHyperspheroid(phs_, v);
        if (!inside_bounds(v)) continue;
      } else {
        base_->sampleUniform(state);  // counted by the state space's sampler
      }
      const ob::Cost h = heuristicSolnCost(state);
      if (bounded && !opt_->isCostBetterThan(h, max_cost)) continue;
      if (min_cost && opt_->isCostBetterThan(h, *min_cost)) continue;
      return true;
    }
    return false;
  }

  unsigned tries_;
  ob::StateSamplerPtr base_;
  const ob::RealVectorBounds& bounds_;
  std::atomic<int64_t>& draws_;
  double radius_ = 0;
  std::shared_ptr<ompl::ProlateHyperspheroid> phs_;
  ompl::RNG rng_;
};

// Path length whose heuristics count as work: the graph searches of the lazy and batch planners
// (LazyPRM's A* after every few milestones, AIT*'s reverse search, BIT*'s queue) evaluate a
// heuristic per vertex they visit, and do that many times per sample, so counting draws and
// checks alone would not bound them (LazyPRM* ran for minutes on 30,000 of those units).
class CountingPathLength : public ob::PathLengthOptimizationObjective {
 public:
  CountingPathLength(const ob::SpaceInformationPtr& si, std::atomic<int64_t>& draws,
                     std::uint_fast32_t seed)
      : PathLengthOptimizationObjective(si), draws_(draws), seed_(seed) {
    setCostToGoHeuristic([&draws](const ob::State* s, const ob::Goal* goal) {
      draws.fetch_add(1, std::memory_order_relaxed);
      return ob::goalRegionCostToGo(s, goal);
    });
  }
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    draws_.fetch_add(1, std::memory_order_relaxed);
    return PathLengthOptimizationObjective::motionCostHeuristic(a, b);
  }
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    // BIT* allocates a new sampler whenever its goals change: each gets its own stream.
    const uint64_t n = allocated_.fetch_add(1);
    return std::make_shared<BallInformedSampler>(pdef, max_calls,
                                                 ompl_support::local_seed(seed_, n), draws_);
  }

 private:
  std::atomic<int64_t>& draws_;
  std::uint_fast32_t seed_;
  mutable std::atomic<uint64_t> allocated_{0};
};

}  // namespace

ob::OptimizationObjectivePtr counting_path_length(const ob::SpaceInformationPtr& si,
                                                  std::atomic<int64_t>& draws,
                                                  std::uint_fast32_t seed) {
  return std::make_shared<CountingPathLength>(si, draws, seed);
}

ob::ProjectionEvaluatorPtr seeded_default_projection(const ob::StateSpacePtr& space,
                                                     std::uint_fast32_t seed) {
  const unsigned from = space->getDimension(), to = 2;
  ompl::RNG rng;
  rng.setLocalSeed(seed);
  Eigen::MatrixXd m(to, from);
  for (unsigned i = 0; i < to; ++i)
    for (unsigned j = 0; j < from; ++j) m(i, j) = rng.gaussian01();
  // Orthonormal rows (Gram-Schmidt), then the columns in units of the box's extent.
  for (unsigned i = 0; i < to; ++i) {
    for (unsigned k = 0; k < i; ++k) m.row(i) -= m.row(i).dot(m.row(k)) * m.row(k);
    m.row(i).normalize();
  }
  const std::vector<double> extent =
      space->as<ob::RealVectorStateSpace>()->getBounds().getDifference();
  for (unsigned j = 0; j < from; ++j)
    if (extent[j] > 0) m.col(j) /= extent[j];
  auto projection = std::make_shared<ob::RealVectorLinearProjectionEvaluator>(space, m);
  projection->setup();
  return projection;
}

}  // namespace mpb::ompl_geometric

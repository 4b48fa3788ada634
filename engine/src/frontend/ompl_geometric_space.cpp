#include "ompl_geometric_space.hpp"

#include <limits>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "ompl_support.hpp"

namespace mpb::ompl_geometric {

namespace ob = ompl::base;

Eigen::Vector3d position(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

bool VoxelStateChecker::isValid(const ob::State* s) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  return map_.free(position(s));
}

bool VoxelSegmentValidator::checkMotion(const ob::State* a, const ob::State* b) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  const bool ok = map_.segment_free(position(a), position(b));
  if (ok)
    ++valid_;
  else
    ++invalid_;
  return ok;
}

bool VoxelSegmentValidator::checkMotion(const ob::State* a, const ob::State* b,
                                        std::pair<ob::State*, double>& last_valid) const {
  if (checkMotion(a, b)) return true;
  const Eigen::Vector3d pa = position(a), pb = position(b);
  double lo = 0.0, hi = 1.0;  // [a, a + lo (b - a)] is free, [a, a + hi (b - a)] is not
  if (map_.free(pa))
    for (int k = 0; k < 10; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (map_.segment_free(pa, pa + mid * (pb - pa)))
        lo = mid;
      else
        hi = mid;
    }
  if (last_valid.first) si_->getStateSpace()->interpolate(a, b, lo, last_valid.first);
  last_valid.second = lo;
  return false;
}

GoalBall::GoalBall(const ob::SpaceInformationPtr& si, const Eigen::Vector3d& goal, double threshold,
                   uint64_t seed)
    : GoalSampleableRegion(si), goal_(goal), rng_(seed) {
  setThreshold(threshold);
}

double GoalBall::distanceGoal(const ob::State* s) const {
  return (position(s) - goal_).norm();
}

void GoalBall::sampleGoal(ob::State* s) const {
  Eigen::Vector3d d;
  {
    std::lock_guard lock(mutex_);
    do d = rng_.uniform_in_box(-Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());
    while (d.squaredNorm() > 1.0);
  }
  const Eigen::Vector3d p = goal_ + getThreshold() * d;
  auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  for (int k = 0; k < 3; ++k) r->values[k] = p[k];
}

unsigned int GoalBall::maxSampleCount() const {
  return std::numeric_limits<unsigned>::max();
}

namespace {

// OMPL's informed sampler for path length, with every draw counted as one unit of work: the
// informed planners (InformedRRT*, SORRT*, BIT*, ...) reject many informed samples before any
// collision check, and a budget counted in checks alone would let them run on unbounded.
class CountingInformedSampler : public ob::InformedSampler {
 public:
  CountingInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls,
                          ob::InformedSamplerPtr inner, std::atomic<int64_t>& checks)
      : InformedSampler(pdef, max_calls), inner_(std::move(inner)), checks_(checks) {}
  bool sampleUniform(ob::State* s, const ob::Cost& max_cost) override {
    checks_.fetch_add(1, std::memory_order_relaxed);
    return inner_->sampleUniform(s, max_cost);
  }
  bool sampleUniform(ob::State* s, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    checks_.fetch_add(1, std::memory_order_relaxed);
    return inner_->sampleUniform(s, min_cost, max_cost);
  }
  bool hasInformedMeasure() const override { return inner_->hasInformedMeasure(); }
  double getInformedMeasure(const ob::Cost& c) const override {
    return inner_->getInformedMeasure(c);
  }
  double getInformedMeasure(const ob::Cost& lo, const ob::Cost& hi) const override {
    return inner_->getInformedMeasure(lo, hi);
  }
  ob::Cost heuristicSolnCost(const ob::State* s) const override {
    return inner_->heuristicSolnCost(s);
  }

 private:
  ob::InformedSamplerPtr inner_;
  std::atomic<int64_t>& checks_;
};

class CountingPathLength : public ob::PathLengthOptimizationObjective {
 public:
  CountingPathLength(const ob::SpaceInformationPtr& si, std::atomic<int64_t>& checks)
      : PathLengthOptimizationObjective(si), checks_(checks) {}
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<CountingInformedSampler>(
        pdef, max_calls,
        PathLengthOptimizationObjective::allocInformedStateSampler(pdef, max_calls), checks_);
  }

 private:
  std::atomic<int64_t>& checks_;
};

}  // namespace

ob::SpaceInformationPtr make_space(const VoxelMap& map, uint64_t seed,
                                   std::atomic<int64_t>& checks) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  const Eigen::Vector3d lo = map.origin(), hi = map.max_corner();
  for (int k = 0; k < 3; ++k) {
    bounds.setLow(k, lo[k]);
    bounds.setHigh(k, hi[k]);
  }
  space->setBounds(bounds);
  const auto sampler_seed = ompl_support::local_seed(seed, 1);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) {
    return std::make_shared<ompl_support::SeededRealVectorSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<VoxelStateChecker>(si, map, checks));
  si->setMotionValidator(std::make_shared<VoxelSegmentValidator>(si, map, checks));
  si->setup();
  return si;
}

ob::ProblemDefinitionPtr make_problem(const ob::SpaceInformationPtr& si,
                                      const FrontEndRequest& request,
                                      std::atomic<int64_t>& checks) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::RealVectorStateSpace> start(si->getStateSpace());
  for (int k = 0; k < 3; ++k) start[k] = request.problem.start[k];
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<GoalBall>(si, request.problem.goal, request.goal_threshold,
                                           derive_seed(request.seed, 2)));
  pdef->setOptimizationObjective(std::make_shared<CountingPathLength>(si, checks));
  return pdef;
}

}  // namespace mpb::ompl_geometric

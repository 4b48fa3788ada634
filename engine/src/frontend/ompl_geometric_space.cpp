#include "ompl_geometric_space.hpp"

#include <memory>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>

namespace mpb::ompl_geometric {

namespace ob = ompl::base;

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

ob::OptimizationObjectivePtr counting_path_length(const ob::SpaceInformationPtr& si,
                                                  std::atomic<int64_t>& checks) {
  return std::make_shared<CountingPathLength>(si, checks);
}

}  // namespace mpb::ompl_geometric

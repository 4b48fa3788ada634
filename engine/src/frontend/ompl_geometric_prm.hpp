#pragma once
// OMPL's PRM and PRM* planned on one thread, so that an iteration budget gives the same roadmap
// and the same path every time. Private to mpbench_frontend (it includes OMPL).
//
// OMPL 1.5's PRM::solve looks for a solution in a second thread that wakes every millisecond,
// and PRM::constructRoadmap alternates growing (random valid samples) and expanding (random
// bounce walks from poorly connected milestones) in slices of wall-clock time (0.4 s / 0.2 s):
// both make the roadmap at the budget's end, and the path taken from it, depend on the
// machine's load. Here the same steps run in slices of work instead: grow for 2 * kSliceUnits
// units, expand for kSliceUnits (OMPL's 2:1 ratio), then draw a goal milestone if the goal
// allows one more and search the roadmap for the best path (OMPL's own
// maybeConstructSolution), until the budget ends. The roadmap, its connection strategy (k-PRM
// or PRM*) and the search are OMPL's.
#include <atomic>
#include <cstdint>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/planners/prm/PRM.h>

#include "ompl_support.hpp"

namespace mpb::ompl_geometric {

template <typename Prm>
class SingleThreadPrm : public ompl_support::Seeded<Prm> {
 public:
  // Work units (draws, checks, heuristic evaluations) per expansion slice.
  static constexpr int64_t kSliceUnits = 500;

  SingleThreadPrm(const ompl::base::SpaceInformationPtr& si, std::uint_fast32_t seed,
                  const std::atomic<int64_t>& work)
      : ompl_support::Seeded<Prm>(si, seed), work_(work) {}

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override {
    namespace ob = ompl::base;
    this->checkValidity();
    auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(this->pdef_->getGoal().get());
    if (!goal) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    while (const ob::State* s = this->pis_.nextStart())
      this->startM_.push_back(this->addMilestone(this->si_->cloneState(s)));
    if (this->startM_.empty()) return ob::PlannerStatus::INVALID_START;
    if (const ob::State* g = this->pis_.nextGoal(ptc))
      this->goalM_.push_back(this->addMilestone(this->si_->cloneState(g)));
    if (this->goalM_.empty()) return ob::PlannerStatus::INVALID_GOAL;

    this->bestCost_ = this->opt_->infiniteCost();
    ob::PathPtr best;
    bool satisfied = false;
    for (bool grow = true; !ptc && !satisfied; grow = !grow) {
      const int64_t until = work_.load(std::memory_order_relaxed) + (grow ? 2 : 1) * kSliceUnits;
      const ob::PlannerTerminationCondition slice(
          [&] { return ptc() || work_.load(std::memory_order_relaxed) >= until; });
      if (grow)
        this->growRoadmap(slice);
      else
        this->expandRoadmap(slice);
      if (this->goalM_.size() < goal->maxSampleCount())
        if (const ob::State* g = this->pis_.nextGoal())
          this->goalM_.push_back(this->addMilestone(this->si_->cloneState(g)));
      ob::PathPtr found;
      satisfied = this->maybeConstructSolution(this->startM_, this->goalM_, found);
      if (found &&
          (!best || this->opt_->isCostBetterThan(found->cost(this->opt_), best->cost(this->opt_))))
        best = found;
    }
    if (!best) return ob::PlannerStatus::TIMEOUT;
    ob::PlannerSolution solution(best);
    solution.setPlannerName(this->getName());
    solution.setOptimized(this->opt_, best->cost(this->opt_), satisfied);
    this->pdef_->addSolutionPath(solution);
    return ob::PlannerStatus::EXACT_SOLUTION;
  }

 private:
  const std::atomic<int64_t>& work_;
};

}  // namespace mpb::ompl_geometric

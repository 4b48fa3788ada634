#include "ompl_support.hpp"

#include <limits>
#include <string>

#include <ompl/util/Console.h>

namespace mpb::ompl_support {

namespace ob = ompl::base;
namespace og = ompl::geometric;

void silence_ompl() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::msg::noOutputHandler();
  });
}

std::uint_fast32_t local_seed(uint64_t seed, uint64_t stream) {
  const auto s = static_cast<std::uint_fast32_t>(derive_seed(seed, stream) & 0xffffffffu);
  return s == 0 ? 1 : s;  // OMPL treats 0 as "no seed set"
}

ob::PlannerTerminationCondition make_termination(const Budget& budget,
                                                 const Stopwatch& plan_started,
                                                 std::function<int64_t()> iterations) {
  if (budget.iterations) {
    const int64_t limit = *budget.iterations;
    return ob::PlannerTerminationCondition(
        [limit, iterations = std::move(iterations)] { return iterations() >= limit; });
  }
  const double limit_ms = budget.time_ms;
  return ob::PlannerTerminationCondition(
      [limit_ms, clock = plan_started] { return clock.elapsed_ms() >= limit_ms; });
}

Eigen::Vector3d position(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

void set_map_bounds(ob::RealVectorBounds& bounds, const VoxelMap& map) {
  const Eigen::Vector3d lo = map.origin(), hi = map.max_corner();
  for (int k = 0; k < 3; ++k) {
    bounds.setLow(k, lo[k]);
    bounds.setHigh(k, hi[k]);
  }
}

std::shared_ptr<const GeodesicInformedSet> informed_set(const FrontEndRequest& request,
                                                        double share, double factor) {
  if (!(share > 0)) return nullptr;
  return std::make_shared<const GeodesicInformedSet>(*request.map, request.problem.start,
                                                     request.problem.goal, request.goal_threshold,
                                                     GeodesicInformedSet::kCell, factor);
}

void InformedRealVectorSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                                  double distance) {
  count();
  SeededRealVectorSampler::sampleUniformNear(state, near, distance);
}

void InformedRealVectorSampler::sampleGaussian(ob::State* state, const ob::State* mean,
                                               double stdDev) {
  count();
  SeededRealVectorSampler::sampleGaussian(state, mean, stdDev);
}

void InformedRealVectorSampler::sampleUniform(ob::State* state) {
  count();
  SeededRealVectorSampler::sampleUniform(state);
  if (!set_ || rng_.uniform01() >= share_) return;
  if (auto p = set_->sample([this] { return rng_.uniform01(); })) {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int k = 0; k < 3; ++k) v[k] = (*p)[k];
  }
}

std::shared_ptr<ob::RealVectorStateSpace> position_space(
    const VoxelMap& map, std::uint_fast32_t sampler_seed,
    std::shared_ptr<const GeodesicInformedSet> informed, double informed_share,
    std::atomic<int64_t>* draws, bool stream_per_sampler) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  set_map_bounds(bounds, map);
  space->setBounds(bounds);
  auto allocated = std::make_shared<std::atomic<uint64_t>>(0);
  space->setStateSamplerAllocator([sampler_seed, informed = std::move(informed), informed_share,
                                   draws, allocated, stream_per_sampler](const ob::StateSpace* s) {
    const uint64_t n = stream_per_sampler ? allocated->fetch_add(1) : 0;
    const auto seed = n == 0 ? sampler_seed : local_seed(sampler_seed, n);
    return std::make_shared<InformedRealVectorSampler>(s, seed, informed, informed_share, draws);
  });
  return space;
}

bool VoxelStateChecker::isValid(const ob::State* s) const {
  if (checks_) checks_->fetch_add(1, std::memory_order_relaxed);
  return map_.free(position(s));
}

bool VoxelSegmentValidator::checkMotion(const ob::State* a, const ob::State* b) const {
  if (checks_) checks_->fetch_add(1, std::memory_order_relaxed);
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

ob::SpaceInformationPtr geometric_space_information(
    const std::shared_ptr<ob::RealVectorStateSpace>& space, const VoxelMap& map,
    std::atomic<int64_t>* checks) {
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<VoxelStateChecker>(si, map, checks));
  si->setMotionValidator(std::make_shared<VoxelSegmentValidator>(si, map, checks));
  si->setup();
  return si;
}

GoalBall::GoalBall(const ob::SpaceInformationPtr& si, const Eigen::Vector3d& goal, double threshold,
                   uint64_t seed, Complete complete)
    : GoalSampleableRegion(si), goal_(goal), complete_(std::move(complete)), rng_(seed) {
  setThreshold(threshold);
}

double GoalBall::distanceGoal(const ob::State* s) const {
  return (position(s) - goal_).norm();
}

void GoalBall::sampleGoal(ob::State* s) const {
  double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int t = 0;; ++t) {
    Eigen::Vector3d d;
    {
      std::lock_guard lock(mutex_);
      do d = rng_.uniform_in_box(-Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());
      while (d.squaredNorm() > 1.0);
    }
    const Eigen::Vector3d p = free_only_ && t == kFreeTries ? goal_ : goal_ + getThreshold() * d;
    for (int k = 0; k < 3; ++k) v[k] = p[k];
    if (complete_) complete_(s);
    if (!free_only_ || t == kFreeTries || si_->isValid(s)) return;
  }
}

unsigned int GoalBall::maxSampleCount() const {
  return max_samples_;
}

ob::ProblemDefinitionPtr make_problem(const ob::SpaceInformationPtr& si,
                                      const FrontEndRequest& request, uint64_t goal_seed,
                                      ob::OptimizationObjectivePtr objective,
                                      GoalBall::Complete complete_goal) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  for (unsigned k = 0; k < si->getStateDimension(); ++k)
    start[k] = k < 3 ? request.problem.start[k] : 0.0;
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<GoalBall>(si, request.problem.goal, request.goal_threshold,
                                           goal_seed, std::move(complete_goal)));
  pdef->setOptimizationObjective(std::move(objective));
  return pdef;
}

std::vector<Eigen::Vector3d> waypoints_to_goal(const og::PathGeometric& path,
                                               const FrontEndRequest& request) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(position(path.getState(i)));
  if (!out.empty() && out.back() != request.problem.goal &&
      request.map->segment_free(out.back(), request.problem.goal))
    out.push_back(request.problem.goal);
  return out;
}

FrontEndResult crash_result(const std::exception& e, const Stopwatch& clock) {
  FrontEndResult result;
  result.status = FrontEndStatus::crash;
  result.reason = std::string("OMPL: ") + e.what();
  result.time_ms = clock.elapsed_ms();
  return result;
}

}  // namespace mpb::ompl_support

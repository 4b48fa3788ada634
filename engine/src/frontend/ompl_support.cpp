#include "ompl_support.hpp"

#include <mutex>

#include <ompl/util/Console.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"

namespace mpb::ompl_support {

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

std::shared_ptr<const GeodesicInformedSet> informed_set(const FrontEndRequest& request,
                                                        double share, double factor) {
  if (!(share > 0)) return nullptr;
  return std::make_shared<const GeodesicInformedSet>(*request.map, request.problem.start,
                                                     request.problem.goal, request.goal_threshold,
                                                     GeodesicInformedSet::kCell, factor);
}

ompl::base::PlannerTerminationCondition make_termination(const Budget& budget,
                                                         const Stopwatch& plan_started,
                                                         std::function<int64_t()> iterations) {
  if (budget.iterations) {
    const int64_t limit = *budget.iterations;
    return ompl::base::PlannerTerminationCondition(
        [limit, iterations = std::move(iterations)] { return iterations() >= limit; });
  }
  const double limit_ms = budget.time_ms;
  return ompl::base::PlannerTerminationCondition(
      [limit_ms, clock = plan_started] { return clock.elapsed_ms() >= limit_ms; });
}

}  // namespace mpb::ompl_support

#include "cli/planning_args.hpp"

#include <limits>

namespace mpb::cli {

FrontEndRequest read_planning_request(Args& args) {
  FrontEndRequest req;
  req.problem.start = args.required_vec3("start");
  req.problem.goal = args.required_vec3("goal");
  req.seed = args.seed("seed", 1);
  req.budget.time_ms = args.number("budget-ms", req.budget.time_ms);
  if (!(req.budget.time_ms > 0)) throw UsageError("--budget-ms must be positive");
  constexpr long long kAbsent = std::numeric_limits<long long>::min();
  if (const long long n = args.integer("budget-iters", kAbsent); n != kAbsent) {
    if (n <= 0) throw UsageError("--budget-iters must be a positive integer");
    req.budget.iterations = n;
  }
  return req;
}

}  // namespace mpb::cli

#include "mpbench/frontend/jps.hpp"

namespace mpb {

FrontEndResult JpsFrontEnd::plan(const FrontEndRequest& request) {
  return plan_on_grid(GridExpansion::jps, heuristic_, max_jump_, request);
}

}  // namespace mpb

#include "mpbench/frontend/jps.hpp"

namespace mpb {

FrontEndResult JpsFrontEnd::plan(const FrontEndRequest& request) {
  return plan_on_grid(search_, GridExpansion::jps, heuristic_, request);
}

}  // namespace mpb

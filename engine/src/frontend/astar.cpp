#include "mpbench/frontend/astar.hpp"

namespace mpb {

FrontEndResult AstarFrontEnd::plan(const FrontEndRequest& request) {
  return plan_on_grid(GridExpansion::astar, heuristic_, 1, request);
}

}  // namespace mpb

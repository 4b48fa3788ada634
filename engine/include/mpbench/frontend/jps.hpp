#pragma once
// Jump point search on the 26-connected grid of the inflated map (Harabor and Grastien, "Online
// graph pruning for pathfinding on grid maps", AAAI 2011), in the 3-D form the paper uses as its
// geometric front-end (section IV-B). Returns the optimal grid path: the same cost as `astar`,
// found by expanding only jump points. See grid_search.hpp for moves, costs and budgets.
#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/grid_search.hpp"

namespace mpb {

class JpsFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs() { return {grid_heuristic_param(GridHeuristic::column)}; }
  explicit JpsFrontEnd(const ParamValues& params) : heuristic_(grid_heuristic_from(params)) {}
  FrontEndResult plan(const FrontEndRequest& request) override;

 private:
  GridHeuristic heuristic_;
};

}  // namespace mpb

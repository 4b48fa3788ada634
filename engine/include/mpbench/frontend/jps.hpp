#pragma once
// Jump point search on the 26-connected grid of the inflated map (Harabor and Grastien, "Online
// graph pruning for pathfinding on grid maps", AAAI 2011), in the 3-D form the paper uses as its
// geometric front-end (section IV-B). Returns the optimal grid path: the same cost as `astar`,
// with JPS's pruning of symmetric paths (only natural and forced successors). See grid_search.hpp
// for moves, costs, budgets and why jumps are one cell long by default.
#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/grid_search.hpp"

namespace mpb {

class JpsFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs() {
    return {grid_heuristic_param(GridHeuristic::column),
            {"max_jump",
             1,
             1,
             64,
             "cells a jump may scan before its cell becomes a jump point (1: every reached cell "
             "is one; no scan)",
             true,
             {}}};
  }
  explicit JpsFrontEnd(const ParamValues& params)
      : heuristic_(grid_heuristic_from(params)), max_jump_(params.get_int("max_jump")) {}
  FrontEndResult plan(const FrontEndRequest& request) override;
  void prepare(const FrontEndRequest& request) override {
    prepare_grid_search(request, heuristic_);
  }

 private:
  GridHeuristic heuristic_;
  int max_jump_;
};

}  // namespace mpb

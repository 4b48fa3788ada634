#pragma once
// Plain A* on the 26-connected grid with exactly the moves and costs of `jps`: the optimality
// reference that JPS is tested against, and a baseline for its speed-up.
#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/grid_search.hpp"

namespace mpb {

class AstarFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs() { return {grid_heuristic_param(GridHeuristic::octile)}; }
  explicit AstarFrontEnd(const ParamValues& params) : heuristic_(grid_heuristic_from(params)) {}
  FrontEndResult plan(const FrontEndRequest& request) override;
  void prepare(const FrontEndRequest& request) override {
    prepare_grid_search(request, heuristic_);
  }

 private:
  GridHeuristic heuristic_;
};

}  // namespace mpb

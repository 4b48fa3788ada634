#pragma once
// The dispersion planner (Jarin-Lipschitz et al., ICRA 2021; the paper's state-space search
// front-end, section IV-B): offline, a lattice of double-integrator primitives whose vertices
// minimise dispersion (frontend/lattice.hpp), cached on disk (frontend/lattice_cache.hpp);
// online, A* over that lattice translated to the start, primitives collision-checked densely on
// the inflated map and kept inside the map box shrunk by `face_margin` on the side faces and the
// ceiling (StateBox; primitives that leave it are taken up only when the search has exhausted
// it), until a lattice state lies within goal_threshold of the goal. Plans in 3-D.
// time_ms counts the search only: loading or building the lattice is the offline stage.
#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/lattice.hpp"
#include "mpbench/frontend/state_box.hpp"

namespace mpb {

class DispersionFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs();
  explicit DispersionFrontEnd(const ParamValues& params);

  FrontEndResult plan(const FrontEndRequest& request) override;

  // The lattice parameters this planner uses for the given robot limits.
  LatticeParams lattice_params(const RobotLimits& limits) const;

 private:
  // Weighted A* over the lattice, inside `box` first, then in the map box when the box holds no
  // route.
  FrontEndResult search(const FrontEndRequest& request, const Lattice& lattice,
                        const StateBox& box) const;

  LatticeParams lattice_;  // v_max and a_max are filled in from each request
  double heuristic_weight_;
  bool distance_field_;    // heuristic: also the obstacle-aware goal distance (GoalDistance)
  double heuristic_cell_;  // m; cube size of that field
  int64_t max_expansions_;
  double face_margin_;  // m; inside the side faces and the ceiling (frontend/state_box.hpp)
};

}  // namespace mpb

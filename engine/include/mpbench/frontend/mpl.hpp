#pragma once
// Search-based planning over motion primitives (Liu, Atanasov, Mohta and Kumar, "Search-based
// motion planning for quadrotors using linear quadratic minimum time control", IROS 2017), the
// paper's input-space search front-end (section IV-B).
//
// State (p, v) of a double integrator; inputs are the constant accelerations on a uniform grid
// of `accel_levels` values per axis in [-a_max, a_max]^3, each held for `dt`. With `input` =
// jerk, the state is (p, v, a) of a triple integrator and the inputs are constant jerks in
// [-jerk_max, jerk_max]^3 (|a_i| <= a_max enforced at every state). Edge cost is the LQMT cost
// (|u|^2 + rho) dt. Weighted A*: f = g + w rho T, T the larger of the admissible free-space
// bound (per axis, the minimum time to come within the goal threshold along that axis under
// v_max and a_max) and the obstacle-aware goal distance (GoalDistance) covered at v_max; a
// successor whose cube cannot reach the goal is dropped, and so is a primitive that leaves the
// map box shrunk by `face_margin` on the side faces and the ceiling (StateBox) is deferred: only
// when the search has exhausted that box does it take such primitives up. ||v|| <= v_max
// along every primitive (the robot's bound is a norm). Primitives are checked densely: every chord
// between samples spaced at most one map cell apart must pass segment_free. From a start at rest
// the reachable states lie on a lattice (positions in steps of a_step dt^2 / 2, velocities in steps
// of a_step dt), so duplicates are pruned exactly by their lattice key. Failure modes:
// `expansion_limit` after `max_expansions`, `timeout` on the request's budget, `no_path` when the
// open list empties. Defaults were tuned with Optuna (docs/frontends.md, MPL).
#include <cstdint>

#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/frontend/motion_primitive.hpp"
#include "mpbench/frontend/state_box.hpp"

namespace mpb {

class MplFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs();
  explicit MplFrontEnd(const ParamValues& params);
  FrontEndResult plan(const FrontEndRequest& request) override;

 private:
  // Weighted A*, inside `box` first, then in the map box when the box holds no route.
  FrontEndResult search(const FrontEndRequest& request, const StateBox& box) const;

  double dt_;                // s; duration of every primitive
  int accel_levels_;         // acceleration values per axis, spread uniformly over [-a_max, a_max]
  double rho_;               // weight of time against control effort in the LQMT cost
  double heuristic_weight_;  // > 1 trades optimality for speed (weighted A*)
  PrimitiveInput input_;     // acceleration: (p, v) states; jerk: (p, v, a) states
  double jerk_max_;          // m/s^3, per axis, for jerk inputs
  bool distance_field_;      // heuristic: also the obstacle-aware goal distance (GoalDistance)
  double heuristic_cell_;    // m; cube size of that field
  int64_t max_expansions_;
  double face_margin_;  // m; inside the side faces and the ceiling (frontend/state_box.hpp)
};

}  // namespace mpb

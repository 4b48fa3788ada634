#pragma once
// RRT* (Karaman and Frazzoli 2011; the paper's geometric sampling front-end, section IV-B) in R^3
// through OMPL's geometric::RRTstar: states are positions in the map's box, validity and motion
// checks are exact voxel queries on the inflated map, and the goal is the ball of
// `goal_threshold` around the goal. It keeps improving for its whole budget (or, with
// cost_threshold, until a path is short enough) and returns its best exact path; with an
// iteration budget it is deterministic for the seed.
#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb {

class RrtStarFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs();
  explicit RrtStarFrontEnd(const ParamValues& params);

  FrontEndResult plan(const FrontEndRequest& request) override;

 private:
  double range_;            // m; longest edge added in one step
  double goal_bias_;        // share of samples drawn in the goal ball
  double rewire_factor_;    // scales the k-nearest (or radius) rewiring neighbourhood
  bool k_nearest_;          // rewire among k nearest (true) or within a radius
  bool delay_cc_;           // sort neighbours by cost before collision checks
  double informed_share_;   // share of position samples from the geodesic informed set
  double informed_factor_;  // that set: paths up to this multiple of the shortest
  double cost_threshold_;   // stop at a path this multiple of the start-goal distance (0: never)
  bool kd_tree_;            // the tree in a k-d tree (else OMPL's GNAT)
};

}  // namespace mpb

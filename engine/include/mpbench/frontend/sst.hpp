#pragma once
// SST, Stable Sparse RRT (Li, Littlefield and Bekris 2016; the paper's input-space sampling
// front-end, section IV-B), through OMPL's control::SST on a 3-D double integrator: the state is
// position and velocity, the control a constant acceleration held for a duration OMPL samples.
// Validity: position free on the inflated map, every step inside the map box shrunk by
// `face_margin` on the side faces and the ceiling (StateBox; samples come from the whole map box),
// ||v|| <= v_max; ||a|| <= a_max by construction of the control sampler. Objective: minimum time
// (see docs/frontends-sampling.md). Runs for its whole budget and returns its best exact solution
// as states, waypoints and duration.
#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb {

class SstFrontEnd : public FrontEnd {
 public:
  static ParamSpecs param_specs();
  explicit SstFrontEnd(const ParamValues& params);

  FrontEndResult plan(const FrontEndRequest& request) override;

 private:
  double goal_bias_;
  double selection_radius_voxels_;  // in map voxels, so the radii follow the map's resolution
  double pruning_radius_voxels_;
  double velocity_weight_;  // s; converts velocity differences into metres in the metric
  double step_size_;        // s; propagation step, also the spacing of returned states
  int min_steps_;
  int max_steps_;
  bool steer_;              // controls steer towards the sampled state (else accelerations)
  double informed_share_;   // share of position samples from the geodesic informed set
  double informed_factor_;  // that set: paths up to this multiple of the shortest
  double face_margin_;      // m; inside the side faces and the ceiling (frontend/state_box.hpp)
};

}  // namespace mpb

#pragma once
// The box the positions of a kinodynamic front-end's states and motions must stay in (MPL,
// Dispersion, SST): the map box shrunk by `face_margin` on its four side faces and its ceiling.
//
// Why: the trial's checks require only the robot's centre to stay inside the side faces and the
// ceiling (they are where the map ends, not obstacles), and the corridor lets the back-end use the
// whole map box. A kinodynamic plan that runs along a face is therefore flown there, and the
// tracking error (about 2 cm on average, up to 8 cm where the idle paper run's six face exits
// happened; docs/simulator.md) carries the flown centre out of the map. Keeping the front-end's
// plan a few centimetres inside gives the back-end and the controller that room. The floor keeps
// its own rule (it is an obstacle of the planning map, inflated like every obstacle; docs/maps.md),
// so its face is not moved.
//
// The margin yields to the problem: the box grows, per face, just enough to hold the start and
// the goal, so a start or goal closer to a face than the margin (a hand-made problem; the trials'
// problems keep the robot radius from every face) still plans instead of failing.
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/params.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct StateBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();

  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  // True when p(t) = p0 + v0 t + a0 t^2 / 2 + j t^3 / 6 stays in the box for every t in [0, T]:
  // per axis, the ends and the turning points where v_i(t) = 0 inside (0, T), so the answer is
  // exact for the constant-acceleration and constant-jerk pieces every kinodynamic front-end flies.
  bool contains_motion(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                       const Eigen::Vector3d& a0, const Eigen::Vector3d& j, double T) const;
};

// How the lattice searches (MPL, Dispersion) use the box: a successor whose motion leaves it is
// held back, not dropped. The search first exhausts the box; only when its open list empties
// without a goal does it take the held successors up and go on in the map box (closed states stay
// closed). So the margin costs no plan the map box allows, and an infeasible problem is searched
// once.
template <typename Successor>
class BoxFirst {
 public:
  // Whether `s` may be generated now: the box was given up, or `inside()` (its motion stays in
  // the box). Otherwise `s` is held back.
  template <typename Inside>
  bool admit(const Successor& s, Inside inside) {
    if (!in_box_ || inside()) return true;
    held_.push_back(s);
    return false;
  }
  // For an empty open list: false when the search is over; otherwise the box is given up, every
  // held successor has gone to `take` (which generates it), and the search goes on.
  template <typename Take>
  bool leave_box(Take take) {
    if (!in_box_ || held_.empty()) return false;
    in_box_ = false;
    for (const Successor& s : std::exchange(held_, {})) take(s);
    return true;
  }

 private:
  bool in_box_ = true;
  std::vector<Successor> held_;
};

// The map box shrunk by `face_margin` (m, >= 0) on the side faces and the ceiling, the floor
// face unmoved, then grown to hold `problem`'s start and goal.
StateBox kinodynamic_state_box(const VoxelMap& map, double face_margin, const Problem& problem);

// The "face_margin" parameter that MPL, Dispersion and SST declare: one name, default and help.
ParamSpec face_margin_param();

}  // namespace mpb

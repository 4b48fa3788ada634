#include "mpbench/frontend/mpl.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mpbench/core/stopwatch.hpp"
#include "mpbench/frontend/goal_distance.hpp"
#include "mpbench/frontend/motion_primitive.hpp"
#include "mpbench/frontend/state_box.hpp"

namespace mpb {
namespace {

struct Node {
  Eigen::Vector3d p, v, a;  // a: the state's acceleration (jerk inputs; zero otherwise)
  double g;
  int32_t parent;
  int32_t input;  // index into the input set of the primitive that reached this node
  bool closed;
};

struct Open {
  double f, g;
  int32_t node;
};

bool after(const Open& a, const Open& b) {
  if (a.f != b.f) return a.f > b.f;
  if (a.g != b.g) return a.g < b.g;
  return a.node > b.node;
}

// Lattice coordinates of a state, relative to the start.
struct Key {
  std::array<int32_t, 9> k;  // p, v, and a (jerk inputs only; zero otherwise)
  bool operator==(const Key& o) const { return k == o.k; }
};
struct KeyHash {
  size_t operator()(const Key& key) const {
    uint64_t h = 1469598103934665603ull;
    for (int32_t x : key.k) h = (h ^ static_cast<uint32_t>(x)) * 1099511628211ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

// Minimum time to cover `dist` >= 0 along one axis from speed `w` towards it, accelerating at
// most `a` up to at most `vmax` (bang then cruise; the end speed is free).
double axis_min_time(double dist, double w, double a, double vmax) {
  if (dist <= 0) return 0;
  w = std::min(w, vmax);
  const double t1 = (vmax - w) / a;
  const double x1 = w * t1 + 0.5 * a * t1 * t1;
  if (x1 >= dist) return (-w + std::sqrt(w * w + 2 * a * dist)) / a;
  return t1 + (dist - x1) / vmax;
}

}  // namespace

ParamSpecs MplFrontEnd::param_specs() {
  return {
      {"dt", 0.56, 0.05, 2.0, "s; duration of every primitive", false, {}},
      {"accel_levels", 3, 2, 9, "acceleration values per axis over [-a_max, a_max]", true, {}},
      {"rho", 19.0, 0.0, 1e4, "weight of time against control effort (LQMT cost)", false, {}},
      {"heuristic_weight",
       5.7,
       1.0,
       10.0,
       "A* heuristic factor (weighted A*); 1 with heuristic free_space keeps the plan optimal",
       false,
       {}},
      {"input",
       0,
       0,
       1,
       "acceleration: (p, v) states, constant-acceleration primitives (the paper); jerk: "
       "(p, v, a) states, constant-jerk primitives, continuous acceleration",
       true,
       {"acceleration", "jerk"}},
      {"jerk_max",
       0.0,
       0.0,
       100.0,
       "m/s^3; per-axis jerk bound of the jerk inputs; 0: a_max / dt (one primitive reaches a_max "
       "from rest)",
       false,
       {}},
      {"heuristic",
       0,
       0,
       1,
       "distance_field: time along the obstacle-aware goal distance or the free-space bound, "
       "whichever is larger; free_space: the admissible free-space bound alone",
       true,
       {"distance_field", "free_space"}},
      {"heuristic_cell",
       0.37,
       0.1,
       2.0,
       "m; cube size of the goal-distance field (distance_field heuristic)",
       false,
       {}},
      {"max_expansions",
       100000,
       10,
       1e8,
       "expansion cap; reaching it is 'expansion_limit'",
       true,
       {}},
      face_margin_param(),
  };
}

MplFrontEnd::MplFrontEnd(const ParamValues& params)
    : dt_(params.get("dt")),
      accel_levels_(params.get_int("accel_levels")),
      rho_(params.get("rho")),
      heuristic_weight_(params.get("heuristic_weight")),
      input_(params.get_choice("input") == "jerk" ? PrimitiveInput::jerk
                                                  : PrimitiveInput::acceleration),
      jerk_max_(params.get("jerk_max")),
      distance_field_(params.get_choice("heuristic") == "distance_field"),
      heuristic_cell_(params.get("heuristic_cell")),
      max_expansions_(static_cast<int64_t>(params.get("max_expansions"))),
      face_margin_(params.get("face_margin")) {}

FrontEndResult MplFrontEnd::plan(const FrontEndRequest& request) {
  if (auto failed = check_request(request)) return *failed;
  return search(request, kinodynamic_state_box(*request.map, face_margin_, request.problem));
}

FrontEndResult MplFrontEnd::search(const FrontEndRequest& request, const StateBox& box) const {
  const Stopwatch clock;
  const VoxelMap& map = *request.map;
  const Eigen::Vector3d start = request.problem.start, goal = request.problem.goal;
  const double a_max = request.limits.a_max, v_max = request.limits.v_max;
  const double radius = request.goal_threshold;
  const double spacing = map.resolution();

  // The input set: every combination of the per-axis levels of the input (acceleration or jerk).
  const bool jerk = input_ == PrimitiveInput::jerk;
  const double u_max = !jerk ? a_max : jerk_max_ > 0 ? jerk_max_ : a_max / dt_;
  const double u_step = 2 * u_max / (accel_levels_ - 1);
  std::vector<Eigen::Vector3d> inputs;
  for (int i = 0; i < accel_levels_; ++i)
    for (int j = 0; j < accel_levels_; ++j)
      for (int k = 0; k < accel_levels_; ++k)
        inputs.emplace_back(-u_max + i * u_step, -u_max + j * u_step, -u_max + k * u_step);
  auto primitive = [&](const Node& from, const Eigen::Vector3d& u) {
    return jerk ? MotionPrimitive{from.p, from.v, from.a, dt_, u, PrimitiveInput::jerk}
                : MotionPrimitive{from.p, from.v, u, dt_};
  };

  // Lattice steps from a start at rest: acceleration inputs put p on multiples of u dt^2 / 2 and
  // v on multiples of u dt; jerk inputs put p on multiples of u dt^3 / 6, v on u dt^2 / 2 and a
  // on u dt (u = the input step).
  const double qp = jerk ? u_step * dt_ * dt_ * dt_ / 6 : u_step * dt_ * dt_ / 2;
  const double qv = jerk ? u_step * dt_ * dt_ / 2 : u_step * dt_;
  const double qa = u_step * dt_;
  auto key_of = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a) {
    Key key;
    for (int i = 0; i < 3; ++i) {
      key.k[i] = static_cast<int32_t>(std::lround((p[i] - start[i]) / qp));
      key.k[3 + i] = static_cast<int32_t>(std::lround(v[i] / qv));
      key.k[6 + i] = jerk ? static_cast<int32_t>(std::lround(a[i] / qa)) : 0;
    }
    return key;
  };
  // The free-space bound is admissible for both orders: a jerk-limited trajectory with
  // |a_i| <= a_max is one of those the acceleration bound considers. The distance field adds the
  // time to cover the obstacle-aware distance at v_max (less one cube, its resolution).
  std::optional<GoalDistance> field;
  if (distance_field_) field.emplace(map, goal, radius, heuristic_cell_);
  auto heuristic = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    double t = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = goal[i] - p[i];
      const double toward = d >= 0 ? v[i] : -v[i];
      t = std::max(t, axis_min_time(std::abs(d) - radius, toward, a_max, v_max));
    }
    if (field) t = std::max(t, ((*field)(p)-field->cell()) / v_max);
    return heuristic_weight_ * rho_ * t;
  };

  std::vector<Node> nodes;
  std::unordered_map<Key, int32_t, KeyHash> index;
  std::vector<Open> open;
  nodes.reserve(1 << 16);
  index.reserve(1 << 16);
  auto push = [&](int32_t n) {
    open.push_back({nodes[n].g + heuristic(nodes[n].p, nodes[n].v), nodes[n].g, n});
    std::push_heap(open.begin(), open.end(), after);
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  nodes.push_back({start, zero, zero, 0.0, -1, -1, false});
  index.emplace(key_of(start, zero, zero), 0);
  push(0);

  FrontEndResult result;
  result.status = FrontEndStatus::no_path;
  const int64_t budget = request.budget.iterations ? *request.budget.iterations : -1;
  // The successor of node `parent` under input u; one whose primitive leaves the state box waits
  // in `box_first` until the box is exhausted.
  BoxFirst<std::pair<int32_t, size_t>> box_first;
  auto successor = [&](int32_t parent, size_t u) {
    const Node from = nodes[parent];
    const MotionPrimitive prim = primitive(from, inputs[u]);
    // ||v|| <= v_max over the whole primitive (see peak_speed_bound); a is linear in t, so its
    // ends bound it.
    if (prim.peak_speed_bound() > v_max + 1e-9) return;
    const Eigen::Vector3d a1 = jerk ? prim.acceleration(dt_) : zero;
    if ((a1.array().abs() > a_max + 1e-9).any()) return;
    const Eigen::Vector3d p1 = prim.position(dt_), v1 = prim.velocity(dt_);
    if (!map.contains(p1) || (field && !field->reachable(p1))) return;
    if (!box_first.admit({parent, u}, [&] {
          return box.contains_motion(prim.p0, prim.v0, prim.a0, prim.j, dt_);
        }))
      return;
    const double g1 = from.g + prim.cost(rho_);
    const Key key = key_of(p1, v1, a1);
    auto it = index.find(key);
    if (it != index.end() && g1 >= nodes[it->second].g) return;  // no better: skip the check
    if (!prim.collision_free(map, spacing)) return;
    int32_t n;
    if (it == index.end()) {
      n = static_cast<int32_t>(nodes.size());
      nodes.push_back({p1, v1, a1, g1, parent, static_cast<int32_t>(u), false});
      index.emplace(key, n);
    } else {
      n = it->second;
      nodes[n] = {p1, v1, a1, g1, parent, static_cast<int32_t>(u), false};  // reopened
    }
    push(n);
  };

  int32_t reached = -1;
  while (true) {
    if (open.empty()) {
      if (!box_first.leave_box([&](const auto& held) { successor(held.first, held.second); }))
        break;
      continue;  // the box holds no route: on in the map box
    }
    std::pop_heap(open.begin(), open.end(), after);
    const Open top = open.back();
    open.pop_back();
    Node& node = nodes[top.node];
    if (node.closed || top.g > node.g) continue;  // stale entry
    if ((node.p - goal).norm() <= radius) {
      reached = top.node;
      break;
    }
    if (budget >= 0
            ? result.expansions >= budget
            : ((result.expansions & 63) == 0 && clock.elapsed_ms() > request.budget.time_ms)) {
      result.status = FrontEndStatus::timeout;
      break;
    }
    if (result.expansions >= max_expansions_) {
      result.status = FrontEndStatus::expansion_limit;
      break;
    }
    node.closed = true;
    ++result.expansions;
    for (size_t u = 0; u < inputs.size(); ++u) successor(top.node, u);
  }

  if (reached < 0) {
    switch (result.status) {
      case FrontEndStatus::timeout:
        result.reason = budget >= 0 ? "expansion budget of " + std::to_string(budget) + " exhausted"
                                    : "time budget exhausted";
        break;
      case FrontEndStatus::expansion_limit:
        result.reason = "max_expansions (" + std::to_string(max_expansions_) + ") reached";
        break;
      default:
        result.reason = "every primitive sequence from the start is blocked";
    }
    result.time_ms = clock.elapsed_ms();
    return result;
  }

  // Unwind the primitives, then lay out states at their boundaries and waypoints at the samples
  // the collision check used.
  std::vector<int32_t> chain;
  for (int32_t n = reached; n >= 0; n = nodes[n].parent) chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  result.status = FrontEndStatus::solved;
  result.path.push_back(start);
  double t = 0;
  for (size_t k = 0; k < chain.size(); ++k) {
    const Node& n = nodes[chain[k]];
    TimedState s;
    s.t = t;
    s.p = n.p;
    s.v = n.v;
    // The acceleration at this instant: the state's own with jerk inputs; with acceleration
    // inputs the one held from here on (the last state repeats the final primitive's).
    if (jerk)
      s.a = n.a;
    else if (k + 1 < chain.size())
      s.a = inputs[static_cast<size_t>(nodes[chain[k + 1]].input)];
    else if (n.input >= 0)
      s.a = inputs[static_cast<size_t>(n.input)];
    result.states.push_back(s);
    if (k + 1 < chain.size()) {
      const MotionPrimitive prim =
          primitive(n, inputs[static_cast<size_t>(nodes[chain[k + 1]].input)]);
      const auto samples = prim.samples(spacing);
      result.path.insert(result.path.end(), samples.begin() + 1, samples.end());
      t += dt_;
    }
  }
  result.duration_s = t;
  result.length_m = path_length(result.path);
  result.time_ms = clock.elapsed_ms();
  return result;
}

}  // namespace mpb

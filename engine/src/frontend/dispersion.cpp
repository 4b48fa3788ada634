#include "mpbench/frontend/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

#include "mpbench/core/stopwatch.hpp"
#include "mpbench/frontend/goal_distance.hpp"
#include "mpbench/frontend/lattice_cache.hpp"
#include "mpbench/frontend/state_box.hpp"

namespace mpb {
namespace {

struct LatticeNode {
  int vertex;
  Eigen::Vector3i tile;
  double g;
  int parent;       // node index, -1 for the start
  int edge;         // index into the parent vertex's edges (or the start list, see below)
  bool start_list;  // `edge` indexes lattice.start_edges
  bool closed;
};

struct OpenEntry {
  double f;
  uint64_t order;  // insertion counter: deterministic tie-break
  double g;
  int node;
  bool operator>(const OpenEntry& o) const { return f != o.f ? f > o.f : order > o.order; }
};

uint64_t node_key(int vertex, const Eigen::Vector3i& tile) {
  auto part = [](int v) { return static_cast<uint64_t>(static_cast<uint16_t>(v + 32768)); };
  return (static_cast<uint64_t>(vertex) << 48) | (part(tile.x()) << 32) | (part(tile.y()) << 16) |
         part(tile.z());
}

// Pieces a primitive is cut into, for collision checks and for the returned states. A chord
// of a piece of duration h strays at most a_max h^2 / 8 from the curve: at most 2.5 mm for the
// paper's limits with h <= 0.1 s, far inside the 0.3 m inflation.
int pieces(const LatticePrimitive& m, double step) {
  return std::max(1, static_cast<int>(std::ceil(m.duration / step - 1e-9)));
}

bool primitive_free(const VoxelMap& map, const LatticePrimitive& m, const Eigen::Vector3d& offset,
                    double step) {
  const int n = pieces(m, step);
  Eigen::Vector3d previous = offset + m.position(0);
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d p = offset + m.position(m.duration * k / n);
    if (!map.segment_free(previous, p)) return false;
    previous = p;
  }
  return true;
}

}  // namespace

ParamSpecs DispersionFrontEnd::param_specs() {
  const LatticeParams d;
  return {
      {"vertices",
       static_cast<double>(d.vertices),
       4,
       512,
       "lattice vertices (states per tile)",
       true,
       {}},
      {"samples",
       static_cast<double>(d.samples),
       100,
       100000,
       "dense states the lattice's dispersion is minimised over",
       true,
       {}},
      {"half_extent", d.half_extent, 0.25, 5.0, "m; L, the lattice tile is [-L, L]^3", false, {}},
      {"speed_fraction",
       d.speed_fraction,
       0.1,
       1.0,
       "lattice states move at most this share of v_max",
       false,
       {}},
      {"rho", d.limits.rho, 1.0, 1e6, "primitive cost = rho * T + int |a|^2 dt", false, {}},
      {"max_duration", d.limits.max_duration, 0.2, 10.0, "s; longest primitive", false, {}},
      {"edge_factor",
       d.edge_factor,
       1.0,
       10.0,
       "edges reach vertices within this multiple of the dispersion",
       false,
       {}},
      {"max_degree", static_cast<double>(d.max_degree), 1, 2000, "most edges per vertex", true, {}},
      {"lattice_seed",
       static_cast<double>(d.seed),
       0,
       1e9,
       "seed of the dense sample set",
       true,
       {}},
      {"heuristic_weight",
       9.86,
       1.0,
       10.0,
       "A* inflation (weighted A*; tuned); 1 with heuristic free_space keeps the search optimal",
       false,
       {}},
      {"heuristic",
       0,
       0,
       1,
       "distance_field: also the obstacle-aware goal distance (GoalDistance) at v_max; "
       "free_space: the admissible straight-line bound alone",
       true,
       {"distance_field", "free_space"}},
      {"heuristic_cell",
       0.4,
       0.1,
       2.0,
       "m; cube size of the goal-distance field (distance_field heuristic)",
       false,
       {}},
      {"max_expansions", 200000, 1, 1e8, "search cap; reaching it is expansion_limit", true, {}},
      face_margin_param(),
  };
}

DispersionFrontEnd::DispersionFrontEnd(const ParamValues& params)
    : heuristic_weight_(params.get("heuristic_weight")),
      distance_field_(params.get_choice("heuristic") == "distance_field"),
      heuristic_cell_(params.get("heuristic_cell")),
      max_expansions_(params.get_int("max_expansions")),
      face_margin_(params.get("face_margin")) {
  lattice_.vertices = params.get_int("vertices");
  lattice_.samples = params.get_int("samples");
  lattice_.half_extent = params.get("half_extent");
  lattice_.speed_fraction = params.get("speed_fraction");
  lattice_.limits.rho = params.get("rho");
  lattice_.limits.max_duration = params.get("max_duration");
  lattice_.edge_factor = params.get("edge_factor");
  lattice_.max_degree = params.get_int("max_degree");
  lattice_.seed = static_cast<uint64_t>(params.get_int("lattice_seed"));
}

LatticeParams DispersionFrontEnd::lattice_params(const RobotLimits& limits) const {
  LatticeParams p = lattice_;
  p.limits.v_max = limits.v_max;
  p.limits.a_max = limits.a_max;
  return p;
}

FrontEndResult DispersionFrontEnd::plan(const FrontEndRequest& request) {
  if (auto failed = check_request(request)) return *failed;
  try {
    const auto lattice = cached_lattice(lattice_params(request.limits));  // offline stage
    return search(request, *lattice,
                  kinodynamic_state_box(*request.map, face_margin_, request.problem));
  } catch (const std::exception& e) {  // out of memory, or a failed lattice build
    FrontEndResult result;
    result.status = FrontEndStatus::crash;
    result.reason = std::string("dispersion: ") + e.what();
    return result;
  }
}

FrontEndResult DispersionFrontEnd::search(const FrontEndRequest& request,
                                          const Lattice& lattice_ref, const StateBox& box) const {
  const Lattice* lattice = &lattice_ref;
  const Stopwatch clock;
  const VoxelMap& map = *request.map;
  const Eigen::Vector3d start = request.problem.start, goal = request.problem.goal;
  const double period = 2 * lattice->params.half_extent;
  const double step = std::min(0.1, map.resolution() / request.limits.v_max * 2);
  const double rho = lattice->params.limits.rho;
  // The whole primitive, translated by `offset`, inside the box (exact: it is a cubic).
  auto inside_box = [&](const LatticePrimitive& m, const Eigen::Vector3d& offset) {
    return box.contains_motion(offset + m.p0, m.v0, 2 * m.c2, 6 * m.c3, m.duration);
  };
  FrontEndResult result;

  auto offset = [&](const Eigen::Vector3i& tile) -> Eigen::Vector3d {
    return start + period * tile.cast<double>();
  };
  auto position = [&](const LatticeNode& n) -> Eigen::Vector3d {
    return offset(n.tile) + lattice->vertices[n.vertex].p;
  };
  // The straight-line bound is admissible: no primitive covers distance faster than v_max, and
  // energy is never negative. The field adds the obstacle-aware distance (less one cube).
  std::optional<GoalDistance> field;
  if (distance_field_) field.emplace(map, goal, request.goal_threshold, heuristic_cell_);
  auto heuristic = [&](const Eigen::Vector3d& p) {
    double d = (goal - p).norm() - request.goal_threshold;
    if (field) d = std::max(d, (*field)(p)-field->cell());
    return rho * std::max(0.0, d) / request.limits.v_max;
  };

  std::vector<LatticeNode> nodes{{0, Eigen::Vector3i::Zero(), 0.0, -1, -1, false, false}};
  std::unordered_map<uint64_t, int> index{{node_key(0, Eigen::Vector3i::Zero()), 0}};
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<>> open;
  uint64_t order = 0;
  open.push({heuristic_weight_ * heuristic(start), order++, 0.0, 0});

  // The successor of node `from` along edge e of its vertex's list (or of the start list); true
  // when it was pushed. One whose primitive leaves the state box waits in `box_first` until the
  // box is exhausted.
  struct Deferred {
    int from;
    size_t edge;
    bool start_list;
  };
  BoxFirst<Deferred> box_first;
  auto successor = [&](int from, size_t e, bool start_list) {
    const LatticeNode current = nodes[from];
    const auto& edges = start_list ? lattice->start_edges : lattice->edges[current.vertex];
    const LatticeEdge& edge = edges[e];
    const Eigen::Vector3i tile = current.tile + edge.tile;
    const double g = current.g + edge.primitive.cost;
    const uint64_t key = node_key(edge.target, tile);
    auto it = index.find(key);
    if (it != index.end() && (nodes[it->second].closed || nodes[it->second].g <= g)) return false;
    const Eigen::Vector3d there =
        offset(current.tile) + edge.primitive.position(edge.primitive.duration);
    if (map.blocked(there) || (field && !field->reachable(there))) return false;
    if (!box_first.admit({from, e, start_list},
                         [&] { return inside_box(edge.primitive, offset(current.tile)); }))
      return false;
    if (!primitive_free(map, edge.primitive, offset(current.tile), step)) return false;
    int id;
    if (it == index.end()) {
      id = static_cast<int>(nodes.size());
      // Named fields: the two flags were once swapped here, so every node reached by the start's
      // uncapped list was born closed and never expanded.
      nodes.push_back({.vertex = edge.target,
                       .tile = tile,
                       .g = g,
                       .parent = from,
                       .edge = static_cast<int>(e),
                       .start_list = start_list,
                       .closed = false});
      index.emplace(key, id);
    } else {
      id = it->second;
      nodes[id].g = g;
      nodes[id].parent = from;
      nodes[id].edge = static_cast<int>(e);
      nodes[id].start_list = start_list;
    }
    open.push({g + heuristic_weight_ * heuristic(there), order++, g, id});
    return true;
  };

  int found = -1;
  while (true) {
    if (open.empty()) {
      const auto take = [&](const Deferred& d) { successor(d.from, d.edge, d.start_list); };
      if (!box_first.leave_box(take)) break;
      continue;  // the box holds no route: on in the map box
    }
    const OpenEntry top = open.top();
    open.pop();
    if (nodes[top.node].closed || top.g > nodes[top.node].g) continue;  // stale entry
    if (request.budget.iterations
            ? result.expansions >= *request.budget.iterations
            : (result.expansions % 64 == 0 && clock.elapsed_ms() >= request.budget.time_ms)) {
      result.status = FrontEndStatus::timeout;
      result.reason = "the budget ran out before the lattice reached the goal region";
      break;
    }
    if (result.expansions >= max_expansions_) {
      result.status = FrontEndStatus::expansion_limit;
      result.reason = "reached max_expansions";
      break;
    }
    nodes[top.node].closed = true;
    const LatticeNode current = nodes[top.node];
    const Eigen::Vector3d here = position(current);
    if ((here - goal).norm() <= request.goal_threshold) {
      found = top.node;
      break;
    }
    ++result.expansions;
    // Successors along one edge list; returns how many were pushed.
    auto expand = [&](bool start_list) {
      const auto& edges = start_list ? lattice->start_edges : lattice->edges[current.vertex];
      int pushed = 0;
      for (size_t e = 0; e < edges.size(); ++e) pushed += successor(top.node, e, start_list);
      return pushed;
    };
    // A start next to an obstacle or the ceiling may find most of the capped edges of the
    // state at rest blocked; then it falls back on every feasible edge out of rest.
    constexpr int kFewStartEdges = 8;
    if (expand(false) < kFewStartEdges && top.node == 0) expand(true);
  }
  if (found < 0 && open.empty() && result.status == FrontEndStatus::crash) {
    result.status = FrontEndStatus::no_path;
    result.reason = "the lattice has no collision-free path to the goal region";
  }

  if (found >= 0) {
    std::vector<int> chain;
    for (int n = found; n >= 0; n = nodes[n].parent) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    double t0 = 0;
    for (size_t c = 1; c < chain.size(); ++c) {
      const LatticeNode& from = nodes[chain[c - 1]];
      const LatticeNode& to = nodes[chain[c]];
      const auto& edges = to.start_list ? lattice->start_edges : lattice->edges[from.vertex];
      const LatticePrimitive& m = edges[to.edge].primitive;
      const Eigen::Vector3d o = offset(from.tile);
      const int n = pieces(m, step);
      for (int k = 0; k < n; ++k) {
        const double t = m.duration * k / n;
        result.states.push_back({t0 + t, o + m.position(t), m.velocity(t), m.acceleration(t)});
      }
      t0 += m.duration;
      if (c + 1 == chain.size())
        result.states.push_back(
            {t0, o + m.position(m.duration), m.velocity(m.duration), m.acceleration(m.duration)});
    }
    if (result.states.empty())
      result.states.push_back(
          {0, start, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});  // start in goal
    result.states.front().p = start;  // exact, not start + 0 * ...
    for (const TimedState& s : result.states) result.path.push_back(s.p);
    result.duration_s = t0;
    result.length_m = path_length(result.path);
    result.status = FrontEndStatus::solved;
  }
  result.time_ms = clock.elapsed_ms();
  return result;
}

}  // namespace mpb

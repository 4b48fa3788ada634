#pragma once
// The offline half of the dispersion planner (Jarin-Lipschitz et al., "Dispersion-minimizing
// motion primitives for search-based motion planning", ICRA 2021): a state lattice whose
// vertices are chosen greedily to minimise dispersion, in the primitive-cost metric, over a
// dense set of states.
//
// Vertices are states (p, v) with p in the box [-L, L]^3. The lattice tiles space with period
// 2L: vertex i stands for every state (p_i + 2L k, v_i), k in Z^3, so the graph closes on itself
// and positions of graph nodes are exact (no rounding, exact duplicate detection). The distance
// from the lattice to a state x is min over vertices i and neighbouring tiles k of
// cost(vertex i at tile k -> x); the dispersion is the largest such distance over the sample
// set. Greedy farthest-point selection (k-centre) starts at the state at rest and repeatedly adds
// the sample farthest from the current set. Edges join each vertex to every tiled vertex within
// `edge_factor` times the dispersion, cheapest first, at most `max_degree` of them. The start of
// a plan (vertex 0 at tile 0) has its own list: every feasible edge out of the state at rest.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mpbench/frontend/lattice_primitive.hpp"

namespace mpb {

struct LatticeParams {
  PrimitiveLimits limits;
  double half_extent = 1.0;  // m; L, vertex positions lie in [-L, L]^3, the tile period is 2L
  int vertices = 128;        // lattice vertices, the zero state first
  int samples = 3000;        // dense states the dispersion is measured on
  // Sampled (and so vertex) speeds are at most speed_fraction * v_max: a state at full speed
  // can hardly be reached or left by a primitive that must stay below v_max throughout.
  double speed_fraction = 0.3;
  double edge_factor = 1.5;  // keep edges with cost <= edge_factor * dispersion
  int max_degree = 64;       // at most this many edges per vertex, cheapest first
  uint64_t seed = 1;         // of the dense sample set

  // Every field in full precision: the cache key, so two parameter sets share a library only
  // when they are equal.
  std::string key() const;
};

struct LatticeEdge {
  int target = 0;                                  // vertex index
  Eigen::Vector3i tile = Eigen::Vector3i::Zero();  // the target's tile offset, in periods
  LatticePrimitive primitive;                      // from the source vertex (tile 0) to the target
  bool operator==(const LatticeEdge&) const = default;
};

struct Lattice {
  LatticeParams params;
  std::vector<LatticeState> vertices;           // vertices[0] is the state at rest
  std::vector<std::vector<LatticeEdge>> edges;  // edges[i]: out of vertex i, by cost
  std::vector<LatticeEdge> start_edges;         // out of the plan's start, by cost, uncapped
  double dispersion = 0;                        // over the sample set, in cost units
  bool operator==(const Lattice& o) const {
    return params.key() == o.params.key() && vertices == o.vertices && edges == o.edges &&
           start_edges == o.start_edges && dispersion == o.dispersion;
  }
};

// The dense sample set: the state at rest first, then positions uniform in [-L, L]^3 and
// velocities uniform in the ball ||v|| <= speed_fraction * v_max, from params.seed.
std::vector<LatticeState> lattice_samples(const LatticeParams& params);

// max over samples of the cost from the tiled `set` to the sample (+inf if one is unreachable).
double lattice_dispersion(const std::vector<LatticeState>& set,
                          const std::vector<LatticeState>& samples, const LatticeParams& params);

// The greedy construction described above. Deterministic for its parameters.
Lattice build_lattice(const LatticeParams& params);

}  // namespace mpb

#include "mpbench/frontend/lattice.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The 27 tile offsets around (and including) the origin tile.
std::vector<Eigen::Vector3i> neighbour_tiles() {
  std::vector<Eigen::Vector3i> tiles;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) tiles.emplace_back(x, y, z);
  return tiles;
}

LatticeState shifted(const LatticeState& s, const Eigen::Vector3i& tile, double period) {
  return {s.p + period * tile.cast<double>(), s.v};
}

// Lowers distance[s] to the cost from `vertex` (all its tiles) to each sample.
void relax(const LatticeState& vertex, const std::vector<LatticeState>& samples,
           const LatticeParams& params, std::vector<double>& distance) {
  const double period = 2 * params.half_extent;
  for (const Eigen::Vector3i& tile : neighbour_tiles()) {
    const LatticeState from = shifted(vertex, tile, period);
    for (size_t s = 0; s < samples.size(); ++s) {
      if (primitive_cost_lower_bound(from, samples[s], params.limits) >= distance[s]) continue;
      if (auto m = solve_primitive(from, samples[s], params.limits))
        distance[s] = std::min(distance[s], m->cost);
    }
  }
}

}  // namespace

std::string LatticeParams::key() const {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "lattice/v2 v_max=%.17g a_max=%.17g rho=%.17g max_duration=%.17g L=%.17g "
      "vertices=%d samples=%d speed_fraction=%.17g edge_factor=%.17g max_degree=%d seed=%llu",
      limits.v_max, limits.a_max, limits.rho, limits.max_duration, half_extent, vertices, samples,
      speed_fraction, edge_factor, max_degree, static_cast<unsigned long long>(seed));
  return buf;
}

std::vector<LatticeState> lattice_samples(const LatticeParams& params) {
  std::vector<LatticeState> out{LatticeState{}};
  Rng rng(params.seed);
  const double L = params.half_extent, v_max = params.speed_fraction * params.limits.v_max;
  while (static_cast<int>(out.size()) < params.samples) {
    LatticeState s;
    s.p = rng.uniform_in_box(Eigen::Vector3d::Constant(-L), Eigen::Vector3d::Constant(L));
    do
      s.v = rng.uniform_in_box(Eigen::Vector3d::Constant(-v_max), Eigen::Vector3d::Constant(v_max));
    while (s.v.norm() > v_max);
    out.push_back(s);
  }
  return out;
}

double lattice_dispersion(const std::vector<LatticeState>& set,
                          const std::vector<LatticeState>& samples, const LatticeParams& params) {
  std::vector<double> distance(samples.size(), kInf);
  for (const LatticeState& v : set) relax(v, samples, params, distance);
  // A member of the set is at distance zero from it (a primitive from a moving state back to
  // itself would be a loop, not "staying").
  for (size_t s = 0; s < samples.size(); ++s)
    if (std::find(set.begin(), set.end(), samples[s]) != set.end()) distance[s] = 0;
  return *std::max_element(distance.begin(), distance.end());
}

Lattice build_lattice(const LatticeParams& params) {
  Lattice lattice;
  lattice.params = params;
  const std::vector<LatticeState> samples = lattice_samples(params);
  std::vector<double> distance(samples.size(), kInf);
  std::vector<bool> chosen(samples.size(), false);

  // Greedy farthest-point selection; the first pick is the zero state (sample 0), so a plan can
  // start at rest. Ties go to the lowest index, so the result is deterministic.
  size_t next = 0;
  while (static_cast<int>(lattice.vertices.size()) < params.vertices) {
    chosen[next] = true;
    distance[next] = 0;
    lattice.vertices.push_back(samples[next]);
    relax(samples[next], samples, params, distance);
    double farthest = -1;
    for (size_t s = 0; s < samples.size(); ++s)
      if (!chosen[s] && distance[s] > farthest) {
        farthest = distance[s];
        next = s;
      }
    if (farthest < 0) break;  // every sample is a vertex
  }
  lattice.dispersion = *std::max_element(distance.begin(), distance.end());

  // Edges: every tiled vertex within edge_factor * dispersion, cheapest first.
  const double period = 2 * params.half_extent;
  const double reach = params.edge_factor * lattice.dispersion;
  lattice.edges.resize(lattice.vertices.size());
  for (size_t i = 0; i < lattice.vertices.size(); ++i) {
    std::vector<LatticeEdge>& out = lattice.edges[i];

    for (size_t j = 0; j < lattice.vertices.size(); ++j)
      for (const Eigen::Vector3i& tile : neighbour_tiles()) {
        if (j == i && tile.isZero()) continue;
        const LatticeState to = shifted(lattice.vertices[j], tile, period);
        if (primitive_cost_lower_bound(lattice.vertices[i], to, params.limits) > reach) continue;
        auto m = solve_primitive(lattice.vertices[i], to, params.limits);
        if (m && m->cost <= reach) out.push_back({static_cast<int>(j), tile, *m});
      }
    std::stable_sort(out.begin(), out.end(), [](const LatticeEdge& a, const LatticeEdge& b) {
      return a.primitive.cost < b.primitive.cost;
    });
    if (static_cast<int>(out.size()) > params.max_degree) out.resize(params.max_degree);
  }
  // The start of a plan (the state at rest) may use every feasible edge: a start next to an
  // obstacle or the map's ceiling often finds all of the cheapest ones blocked. Only the start
  // uses them; the tiled rest states met later keep the capped list, so search stays fast.
  for (size_t j = 0; j < lattice.vertices.size(); ++j)
    for (const Eigen::Vector3i& tile : neighbour_tiles()) {
      if (j == 0 && tile.isZero()) continue;
      const LatticeState to = shifted(lattice.vertices[j], tile, period);
      if (auto m = solve_primitive(lattice.vertices[0], to, params.limits))
        lattice.start_edges.push_back({static_cast<int>(j), tile, *m});
    }
  std::stable_sort(lattice.start_edges.begin(), lattice.start_edges.end(),
                   [](const LatticeEdge& a, const LatticeEdge& b) {
                     return a.primitive.cost < b.primitive.cost;
                   });
  return lattice;
}

}  // namespace mpb

#pragma once
// Maze maps (paper, section III-A): Kruskal's algorithm on a grid of cells gives a spanning-tree
// maze; then every interior wall still standing is deleted with probability p. Walls on the
// outer border always stay.
#include <cstdint>
#include <vector>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {

// The wall graph of an nx x ny cell maze. Cell (i, j) has index i + nx * j. Interior wall w
// separates cells a[w] and b[w]; walls along x (between (i, j) and (i + 1, j)) come first, then
// walls along y, each in index order.
struct MazeLayout {
  int nx = 0, ny = 0;
  std::vector<int> a, b;       // cells either side of each interior wall
  std::vector<bool> standing;  // per interior wall, after Kruskal and the p-deletion
  int removed_by_tree = 0;     // walls Kruskal opened: cells - 1 for a connected maze
  int removed_by_p = 0;        // further walls deleted with probability p
  int wall_count() const { return static_cast<int>(a.size()); }
};

// Kruskal: the interior walls in a seeded random order; a wall is opened when the cells either
// side are not yet connected (union-find). Then each standing wall is deleted with probability
// p, in wall order.
MazeLayout build_maze_layout(int nx, int ny, double p, Rng& rng);

ParamSpecs maze_params();

// `params` are resolved maze parameters (maze_params()); the result's record is filled in.
Result<Environment> generate_maze(const ParamValues& params, uint64_t seed);

}  // namespace mpb

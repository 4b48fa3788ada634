#pragma once
// The one grid-search core behind `jps` and `astar`: best-first search on the 26-connected grid
// of the inflated planning map, with two expansion rules (every neighbour, or jump points).
//
// Moves and costs (shared by both rules, so their optimal costs are equal by construction):
// a move by d in {-1,0,1}^3 costs |d| * resolution (1, sqrt 2 or sqrt 3 cells) and is allowed
// only when every cell of the box spanned by the move is free (no corner cutting). That rule is
// what makes the straight segment between consecutive waypoints pass VoxelMap::segment_free,
// which a corner-cutting diagonal through two blocked cells would not.
//
// Heuristics (both consistent, so the first expansion of the goal is optimal):
// - octile: the 3-D octile distance, exact without obstacles.
// - column: max(octile, sqrt(D2^2 + dz^2)), where D2 is the exact 8-connected distance to the
//   goal's column on the map projected along z (a column is free when any of its cells is). Every
//   3-D move (dx, dy, dz) costs exactly sqrt(c2(dx, dy)^2 + dz^2) and projects onto a legal 2-D
//   move, so by Minkowski's inequality this never overestimates; it is 1-Lipschitz in the move
//   cost, hence consistent. Walls that span the height (mazes, buildings) make it nearly exact,
//   and a start whose column cannot reach the goal's is `no_path` before any 3-D expansion.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/params.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

enum class GridExpansion {
  astar,  // every legal neighbour of an expanded cell is a successor
  jps,    // only jump points are successors (Harabor and Grastien 2011, extended to 3-D)
};

enum class GridHeuristic { octile, column };

struct GridSearchResult {
  FrontEndStatus status = FrontEndStatus::no_path;
  std::vector<Eigen::Vector3i> cells;  // start cell first; collinear runs merged into their ends
  double cost = 0;                     // m; the summed move costs of the optimal grid path
  int64_t expansions = 0;              // cells taken off the open list and expanded
};

// Holds the per-cell arrays between searches, so planning on maps of one size allocates once.
class GridSearch {
 public:
  // `time_ms` is used only when `max_expansions` is negative: a wall-clock budget. Otherwise the
  // search stops after that many expansions, so the outcome does not depend on the machine.
  GridSearchResult search(const VoxelMap& map, const Eigen::Vector3i& start,
                          const Eigen::Vector3i& goal, GridExpansion mode, double time_ms,
                          int64_t max_expansions, GridHeuristic heuristic = GridHeuristic::octile);

 private:
  struct Open {
    double f, g;
    int32_t cell;
  };
  void prepare(const VoxelMap& map, bool project_columns);  // columns: the column heuristic
  void column_distances();  // fills col_dist_ from the goal's column (Dijkstra in 2-D)
  bool legal(int32_t n, int dir) const;
  bool has_forced(int32_t n, int dir) const;
  uint32_t jps_successors(int32_t n, uint32_t arrival_mask) const;
  int32_t jump(int32_t n, int dir, int32_t goal, int& steps) const;
  double heuristic(int32_t n) const;
  void relax(int32_t from, int32_t to, double g, uint32_t arrival_bit, bool keep_ties);
  void push(int32_t cell, double g);

  // Linear offsets of the 26 moves on the padded grid, the cells each move sweeps, and the
  // perpendicular offsets checked for forced neighbours (see grid_search.cpp).
  std::array<int32_t, 26> off_{};
  std::array<std::array<int32_t, 8>, 26> box_{}, perp_{};
  std::array<uint8_t, 26> box_n_{}, perp_n_{};
  // Padded grid: one blocked layer around the map, so neighbour lookups need no bounds tests.
  Eigen::Vector3i pdims_ = Eigen::Vector3i::Zero();
  double resolution_ = 0;
  std::vector<uint8_t> blocked_;
  std::vector<uint8_t> col_free_;  // padded x-y grid: the column holds a free cell
  std::vector<double> col_dist_;   // cells; infinity where the goal's column is unreachable
  std::vector<uint8_t> col_done_;  // settled by column_distances()
  std::array<std::vector<int32_t>, 3> col_buckets_;
  bool use_columns_ = false;
  std::vector<double> g_;
  std::vector<int32_t> parent_;
  std::vector<uint32_t> stamp_;    // 2 * run_: open this run; 2 * run_ + 1: closed this run
  std::vector<uint32_t> arrival_;  // JPS: the directions by which the best g was reached
  std::vector<Open> heap_;
  uint32_t run_ = 0;
  int32_t goal_ = 0;
  Eigen::Vector3i goal_xyz_ = Eigen::Vector3i::Zero();
};

// The shared plan(): checks the request, maps start and goal to cells, searches, and returns the
// waypoints (start, the centres of the interior turning cells, goal). It searches with this
// thread's GridSearch, so the ~20 bytes per cell of search arrays are allocated once per thread
// and map size, not once per planner: the runner makes a planner per trial, and first-touching
// 20 MB cost more than the search itself on a default map.
FrontEndResult plan_on_grid(GridExpansion mode, GridHeuristic heuristic,
                            const FrontEndRequest& request);

// The `heuristic` parameter both grid planners declare (choices "column", "octile").
ParamSpec grid_heuristic_param(GridHeuristic default_value);
GridHeuristic grid_heuristic_from(const ParamValues& values);

}  // namespace mpb

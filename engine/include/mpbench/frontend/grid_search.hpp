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
// Heuristics (both consistent and admissible):
// - octile: the 3-D octile distance, exact without obstacles.
// - column: max(octile, sqrt(D2^2 + dz^2)), where D2 is the exact 8-connected distance to the
//   goal's column on the map projected along z (a column is free when any of its cells is). Every
//   3-D move (dx, dy, dz) costs exactly sqrt(c2(dx, dy)^2 + dz^2) and projects onto a legal 2-D
//   move, so by Minkowski's inequality this never overestimates; it is 1-Lipschitz in the move
//   cost, hence consistent. Walls that span the height (mazes, buildings) make it nearly exact,
//   and a start whose column cannot reach the goal's is `no_path` before any 3-D expansion.
//
// Why the work is what it is: the octile metric has many shortest paths, and the cells on them
// (between start and goal they fill a zonotope of ~10^5 cells on a 20 m default-map problem) all
// have f = octile(start, goal). When obstacles make the optimum even 2 % longer, every one of
// them reachable without detour has f below the optimum, and any A*-like search with an
// admissible heuristic must expand it. The search therefore aims at cheap expansions:
// - the open list is a bucket queue (bucket_queue.hpp), exact by label correcting;
// - a cell's 26 neighbours are read once into a bit mask; legal moves and forced neighbours are
//   table lookups on it;
// - the search is bound by memory latency (cache misses on the cell records, read in f order all
//   over the region), so JPS prefetches all successors' records before comparing any;
// - JPS's pruning (natural and forced successors only) cuts the successors generated per
//   expansion from up to 26 to about 3. Its jumps are one cell long by default (`max_jump`):
//   in cluttered 3-D maps nearly every scanned cell has a forced neighbour or a sub-scan that
//   finds one, so longer jumps expanded barely fewer cells (117,000 against 147,000 with 6 on the
//   slowest default problem) for 2.5 times the work.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/params.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "mpbench/frontend/bucket_queue.hpp"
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
  int64_t generated = 0;               // successors handed to the open list (relaxations)
};

// Holds the per-cell arrays between searches, so planning on maps of one size allocates once.
class GridSearch {
 public:
  // `time_ms` is used only when `max_expansions` is negative: a wall-clock budget, measured from
  // `started` (the plan's start) or else from this call, so the set-up (copying the map, the
  // column distances) counts against it. Otherwise the search stops after that many expansions,
  // so the outcome does not depend on the machine. The budget is checked once the set-up is done
  // and then during the search: a budget spent by the set-up (or zero) is `timeout` with no
  // expansion.
  GridSearchResult search(const VoxelMap& map, const Eigen::Vector3i& start,
                          const Eigen::Vector3i& goal, GridExpansion mode, double time_ms,
                          int64_t max_expansions, GridHeuristic heuristic = GridHeuristic::octile,
                          int max_jump = 1, const Stopwatch* started = nullptr);

  // Map-level set-up, done before the plan and outside its time: sizes the per-cell arrays for
  // `map`'s dimensions (reserve), copies the map into the padded grid and, for the column
  // heuristic, projects its free columns (as jps3d's updateMap() copies the map once, outside
  // plan()). The next search on this same map object skips that copy; any later one copies again.
  void prepare_map(const VoxelMap& map, GridHeuristic heuristic);
  void drop_prepared_map() { prepared_map_ = nullptr; }  // a plan that ended before searching
  // Sizes the per-cell arrays for maps of `map`'s dimensions and writes every element, so their
  // pages are touched here: a search on such a map then allocates and first-touches none of them
  // (21 MB on a 20 x 10 x 5 m map at 0.1 m: 20-30 ms of page faults on a thread's first plan).
  void reserve(const VoxelMap& map);

  // The open list's bucket width in cells (bucket_queue.hpp). The cost found does not depend on
  // it, the work does: 1/16 expanded 18 % fewer cells than 1/4 and half as many as 1 on 200
  // default obstacle maps.
  void set_bucket_width(double cells) { bucket_width_ = cells; }

 private:
  void copy_map(const VoxelMap& map, bool project_columns);  // reserve(), then the map's cells
  void column_distances();  // fills col_dist_ from the goal's column (Dijkstra in 2-D)
  uint32_t blocked_around(int32_t n) const;  // bit k: the neighbour in direction k is blocked
  uint32_t jps_successors(uint32_t around, uint32_t arrival_mask) const;
  int32_t jump(int32_t n, uint32_t around, int dir, int32_t goal, int& steps) const;
  double heuristic(int x, int y, int z) const;  // padded coordinates
  void relax(int32_t from, int32_t to, const Eigen::Vector3i& xyz, double g, uint32_t arrival_bit,
             bool keep_ties);
  void push(int32_t cell, const Eigen::Vector3i& xyz, double g);

  std::array<int32_t, 26> off_{};     // linear offsets of the 26 moves on the padded grid
  std::array<int32_t, 9> row_off_{};  // the 3 x 3 rows (dy, dz) of a cell's neighbourhood
  // Padded grid: one blocked layer around the map, so neighbour lookups need no bounds tests.
  Eigen::Vector3i pdims_ = Eigen::Vector3i::Zero();
  double resolution_ = 0;
  std::vector<uint8_t> blocked_;
  std::vector<uint8_t> col_free_;  // padded x-y grid: the column holds a free cell
  std::vector<double> col_dist_;   // cells; infinity where the goal's column is unreachable
  std::vector<uint8_t> col_done_;  // settled by column_distances()
  std::array<std::vector<int32_t>, 3> col_buckets_;
  bool use_columns_ = false;
  const VoxelMap* prepared_map_ = nullptr;  // copied by prepare_map() for the next search
  bool prepared_columns_ = false;
  int max_jump_ = 1;
  double bucket_width_ = 1.0 / 16;
  // Per cell, what a relaxation reads, in one 16-byte record (four to a cache line); the parent
  // is only written on an improvement and read when the path is traced, so it lives apart.
  struct Node {
    double g = 0;
    uint32_t stamp = 0;    // 2 * run_: open this run; 2 * run_ + 1: closed this run
    uint32_t arrival = 0;  // JPS: the directions by which the best g was reached
  };
  static_assert(sizeof(Node) == 16);
  std::vector<Node> nodes_;
  std::vector<int32_t> parent_;
  BucketQueue queue_;
  uint32_t run_ = 0;
  int32_t goal_ = 0;
  Eigen::Vector3i goal_xyz_ = Eigen::Vector3i::Zero();
};

// The shared plan(): checks the request, maps start and goal to cells, searches, and returns the
// waypoints (start, the centres of the interior turning cells, goal). It searches with this
// thread's GridSearch, so the ~20 bytes per cell of search arrays are allocated once per thread
// and map size, not once per planner: the runner makes a planner per trial, and first-touching
// 20 MB cost more than the search itself on a default map. Its time and its wall-clock budget
// run from its entry, so they cover the set-up as well as the search.
FrontEndResult plan_on_grid(GridExpansion mode, GridHeuristic heuristic, int max_jump,
                            const FrontEndRequest& request);

// The grid planners' prepare(): this thread's GridSearch::prepare_map for the request's map,
// outside the plan's time.
void prepare_grid_search(const FrontEndRequest& request, GridHeuristic heuristic);

// The `heuristic` parameter both grid planners declare (choices "column", "octile").
ParamSpec grid_heuristic_param(GridHeuristic default_value);
GridHeuristic grid_heuristic_from(const ParamValues& values);

}  // namespace mpb

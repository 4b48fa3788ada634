#include "mpbench/frontend/grid_search.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "mpbench/core/stopwatch.hpp"

namespace mpb {
namespace {

constexpr int kDirs = 26;
constexpr uint32_t kRootBit = 1u << kDirs;  // the start cell: every direction is a successor
constexpr uint32_t kAllDirs = kRootBit - 1;
constexpr double kTie = 1e-9;  // cells; equal-cost arrivals within this are ties

// Direction tables that do not depend on the map: the 26 moves, their costs in cells, the
// sub-directions (each non-zero component kept or dropped) that JPS follows naturally, and the
// perpendicular offsets whose blocking creates forced neighbours.
struct DirTables {
  std::array<Eigen::Vector3i, kDirs> d;
  std::array<double, kDirs> cost;
  std::array<uint32_t, kDirs> subs;   // natural successors, excluding the direction itself
  std::array<uint32_t, kDirs> ahead;  // directions with no component against this one
  std::array<std::vector<Eigen::Vector3i>, kDirs> box;   // cells a move sweeps, target included
  std::array<std::vector<Eigen::Vector3i>, kDirs> perp;  // offsets w with w_i = 0 where d_i != 0
  // The same as masks over a cell's 26 neighbours (bit k = the neighbour at offset d[k]):
  std::array<uint32_t, kDirs> sweep;       // the cells the move sweeps
  std::array<uint32_t, kDirs> blocked_by;  // the moves whose sweep holds neighbour k
  // For each perpendicular offset w of a move d arriving at n: the bit of n + w, and the cells
  // the parallel move p + w -> n + w (p = n - d) needs free, as offsets from n.
  std::array<std::array<uint32_t, 8>, kDirs> perp_bit, parallel_cells;

  int index(const Eigen::Vector3i& v) const {
    for (int k = 0; k < kDirs; ++k)
      if (d[k] == v) return k;
    return -1;
  }
  // Non-zero vectors s with s_i in {0, v_i}: the directions a move by v "contains".
  static std::vector<Eigen::Vector3i> contained(const Eigen::Vector3i& v) {
    std::vector<Eigen::Vector3i> out;
    for (int m = 1; m < 8; ++m) {
      Eigen::Vector3i s(m & 1 ? v.x() : 0, m & 2 ? v.y() : 0, m & 4 ? v.z() : 0);
      if (s != Eigen::Vector3i::Zero() && std::find(out.begin(), out.end(), s) == out.end())
        out.push_back(s);
    }
    return out;
  }

  DirTables() {
    blocked_by.fill(0);
    int k = 0;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
          if (x || y || z) d[k++] = {x, y, z};
    for (k = 0; k < kDirs; ++k) {
      cost[k] = std::sqrt(static_cast<double>(d[k].cwiseAbs().sum()));
      box[k] = contained(d[k]);
      subs[k] = 0;
      ahead[k] = 0;
      for (int m = 0; m < kDirs; ++m)
        if ((d[m].array() * d[k].array() >= 0).all()) ahead[k] |= 1u << m;
      for (const auto& s : box[k])
        if (s != d[k]) subs[k] |= 1u << index(s);
      for (int m = 0; m < kDirs; ++m) {
        const Eigen::Vector3i& w = d[m];
        if ((w.array() * d[k].array()).cwiseAbs().sum() != 0) continue;
        perp[k].push_back(w);
      }
      sweep[k] = 0;
      for (const auto& s : box[k]) sweep[k] |= 1u << index(s);
      for (const auto& s : box[k]) blocked_by[index(s)] |= 1u << k;
      for (size_t i = 0; i < perp[k].size(); ++i) {
        const Eigen::Vector3i& w = perp[k][i];
        perp_bit[k][i] = 1u << index(w);
        parallel_cells[k][i] = 1u << index(w - d[k]);  // p + w itself
        for (const auto& s : box[k])                   // and the cells the move sweeps from it
          if (s != d[k]) parallel_cells[k][i] |= 1u << index(w - d[k] + s);
      }
    }
  }
};

const DirTables kTables;  // built at load time: no initialisation guard on the hot path
const DirTables& tables() {
  return kTables;
}

// Octile distance in 3-D, in cells: the exact free-space cost under these moves.
double octile(int dx, int dy, int dz) {
  const int a = std::abs(dx), b = std::abs(dy), c = std::abs(dz);
  const int lo = std::min({a, b, c}), hi = std::max({a, b, c}), mid = a + b + c - lo - hi;
  constexpr double kS2 = 1.4142135623730951, kS3 = 1.7320508075688772;
  return kS3 * lo + kS2 * (mid - lo) + (hi - mid);
}

Eigen::Vector3i sign(const Eigen::Vector3i& v) {
  return {(v.x() > 0) - (v.x() < 0), (v.y() > 0) - (v.y() < 0), (v.z() > 0) - (v.z() < 0)};
}

}  // namespace

void GridSearch::reserve(const VoxelMap& map) {
  const Eigen::Vector3i p = map.dims() + Eigen::Vector3i::Constant(2);
  const size_t n = static_cast<size_t>(p.x()) * p.y() * p.z();
  const size_t columns = static_cast<size_t>(p.x()) * p.y();
  if (nodes_.size() != n) {  // assign() writes every record: the pages are touched here
    nodes_.assign(n, Node{});
    parent_.assign(n, -1);
    run_ = 0;
  }
  if (blocked_.size() != n + 3) blocked_.assign(n + 3, 1);  // + 3: blocked_around reads a word
  if (col_free_.size() != columns) {
    col_free_.assign(columns, 0);
    col_dist_.assign(columns, 0);
    col_done_.assign(columns, 0);
  }
}

void GridSearch::prepare_map(const VoxelMap& map, GridHeuristic heuristic) {
  copy_map(map, heuristic == GridHeuristic::column);
  prepared_map_ = &map;
  prepared_columns_ = heuristic == GridHeuristic::column;
}

void GridSearch::copy_map(const VoxelMap& map, bool project_columns) {
  reserve(map);
  const Eigen::Vector3i dims = map.dims();
  pdims_ = dims + Eigen::Vector3i::Constant(2);
  resolution_ = map.resolution();
  std::fill(blocked_.begin(), blocked_.end(), uint8_t{1});
  const size_t columns = static_cast<size_t>(pdims_.x()) * pdims_.y();
  if (project_columns) std::fill(col_free_.begin(), col_free_.end(), uint8_t{0});
  const auto& occ = map.occupancy();
  for (int z = 0; z < dims.z(); ++z)
    for (int y = 0; y < dims.y(); ++y) {
      const size_t src = static_cast<size_t>(dims.x()) * (y + static_cast<size_t>(dims.y()) * z);
      const size_t col = 1 + static_cast<size_t>(pdims_.x()) * (y + 1);
      const uint8_t* in = occ.data() + src;
      uint8_t* out = blocked_.data() + col + columns * (z + 1);
      for (int x = 0; x < dims.x(); ++x) out[x] = in[x] != 0;  // plain loops: they vectorise
      if (!project_columns) continue;
      uint8_t* free_column = col_free_.data() + col;
      for (int x = 0; x < dims.x(); ++x) free_column[x] |= out[x] ^ 1;
    }
  const auto& t = tables();
  auto lin = [&](const Eigen::Vector3i& v) {
    return static_cast<int32_t>(v.x() + pdims_.x() * (v.y() + pdims_.y() * v.z()));
  };
  for (int r = 0; r < 9; ++r) row_off_[r] = lin({0, r % 3 - 1, r / 3 - 1});
  for (int k = 0; k < kDirs; ++k) off_[k] = lin(t.d[k]);
}

// Nine loads of three neighbouring bytes (one per row of the 3 x 3 x 3 block) instead of 26 single
// loads. Bit x + 3 y + 9 z (each in 0..2) of the block is the direction index, except that the
// centre, bit 13, is not a direction: the bits above it move down by one.
uint32_t GridSearch::blocked_around(int32_t n) const {
  static_assert(std::endian::native == std::endian::little, "bytes are read as one word");
  uint32_t block = 0;
  const uint8_t* base = blocked_.data() + n - 1;
  for (int r = 0; r < 9; ++r) {
    uint32_t row;
    std::memcpy(&row, base + row_off_[r], sizeof row);  // blocked_ has 3 bytes of slack
    row &= 0x010101u;
    block |= ((row | (row >> 7) | (row >> 14)) & 7u) << (3 * r);
  }
  return (block & 0x1FFFu) | ((block >> 14) << 13);
}

namespace {

// A move is legal when every cell it sweeps is free (no corner cutting).
bool legal(uint32_t around, int dir) {
  return (around & tables().sweep[dir]) == 0;
}

// A cell n reached by `dir` from p = n - d has a forced neighbour n + w (w perpendicular to d)
// when n + w is free but the parallel move p + w -> n + w is not allowed (p + w or a cell it
// sweeps is blocked): the parallel run that would otherwise reach n + w, and everything beyond
// it, without passing through n is interrupted there, so n must become a jump point. Every cell
// involved is a neighbour of n, so one mask of n's blocked neighbours answers it.
bool has_forced(uint32_t around, int dir) {
  const auto& t = tables();
  const size_t count = t.perp[dir].size();
  for (size_t i = 0; i < count; ++i)
    if (!(around & t.perp_bit[dir][i]) && (around & t.parallel_cells[dir][i])) return true;
  return false;
}

}  // namespace

// Natural successors are the arrival direction and the directions it contains. A jump point with
// a forced neighbour also takes every direction that does not turn back against the arrival:
// several forced offsets can combine into a diagonal that no single offset's rule names, so the
// forced set is taken whole rather than per offset.
uint32_t GridSearch::jps_successors(uint32_t around, uint32_t arrival_mask) const {
  if (arrival_mask & kRootBit) return kAllDirs;
  const auto& t = tables();
  uint32_t succ = 0;
  for (uint32_t m = arrival_mask; m; m &= m - 1) {
    const int dir = __builtin_ctz(m);
    succ |= (1u << dir) | t.subs[dir];
    if (has_forced(around, dir)) succ |= t.ahead[dir];
  }
  return succ;
}

// Steps from n (whose blocked neighbours are `around`) along `dir` until a jump point: the goal,
// a cell with a forced neighbour, the max_jump_-th cell, or (for diagonals) a cell from which a
// contained direction reaches one. -1 when the run is blocked.
int32_t GridSearch::jump(int32_t n, uint32_t around, int dir, int32_t goal, int& steps) const {
  const auto& t = tables();
  const int32_t off = off_[dir];
  const uint32_t subs = t.subs[dir];
  steps = 0;
  if (max_jump_ == 1) {  // every cell is a jump point: no scan, and no look at the next cell
    if (!legal(around, dir)) return -1;
    steps = 1;
    return n + off;
  }
  for (;;) {
    if (!legal(around, dir)) return -1;
    n += off;
    ++steps;
    around = blocked_around(n);
    if (n == goal || has_forced(around, dir) || steps >= max_jump_) return n;
    for (uint32_t m = subs; m; m &= m - 1) {
      int sub_steps = 0;
      if (jump(n, around, __builtin_ctz(m), goal, sub_steps) >= 0) return n;
    }
  }
}

double GridSearch::heuristic(int x, int y, int z) const {
  const double h = octile(x - goal_xyz_.x(), y - goal_xyz_.y(), z - goal_xyz_.z());
  if (!use_columns_) return h;
  const double planar = col_dist_[static_cast<size_t>(x) + static_cast<size_t>(pdims_.x()) * y];
  const double dz = z - goal_xyz_.z();
  const double squared = planar * planar + dz * dz;  // infinite when the goal is unreachable
  return squared > h * h ? std::sqrt(squared) : h;
}

// Dijkstra on the projected x-y grid from the goal's column, with the 2-D form of the move rule:
// a diagonal needs its two side columns free, as every 3-D move with that (dx, dy) sweeps them.
// The queue is a bucket queue of width 1 (Dinitz): no move costs less than 1, so no column in the
// lowest bucket can improve another one there, and all of them are final in any order. A move
// costs at most sqrt 2 < 2, so three buckets in a ring suffice.
void GridSearch::column_distances() {
  const int px = pdims_.x();
  const size_t columns = static_cast<size_t>(px) * pdims_.y();
  col_dist_.assign(columns, std::numeric_limits<double>::infinity());
  col_done_.assign(columns, 0);
  for (auto& bucket : col_buckets_) bucket.clear();
  const int32_t goal_column = goal_xyz_.x() + px * goal_xyz_.y();
  col_dist_[goal_column] = 0;
  col_buckets_[0].push_back(goal_column);
  static const double kS2 = std::sqrt(2.0);
  const int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  size_t pending = 1;
  for (int64_t k = 0; pending; ++k) {
    std::vector<int32_t>& bucket = col_buckets_[k % 3];
    for (size_t i = 0; i < bucket.size(); ++i) {  // only later buckets grow meanwhile
      const int32_t c = bucket[i];
      if (col_done_[c]) continue;  // a duplicate entry
      col_done_[c] = 1;
      const double d = col_dist_[c];
      for (int m = 0; m < 8; ++m) {
        const int32_t next = c + dxs[m] + px * dys[m];
        if (!col_free_[next] || col_done_[next]) continue;  // padding columns are never free
        const bool diagonal = m >= 4;  // sweeps both side columns, c + dx and c + px dy
        if (diagonal && (!col_free_[c + dxs[m]] || !col_free_[c + px * dys[m]])) continue;
        const double cost = diagonal ? kS2 : 1.0;
        const double nd = d + cost;
        if (nd < col_dist_[next]) {
          col_dist_[next] = nd;
          col_buckets_[static_cast<size_t>(nd) % 3].push_back(next);
          ++pending;
        }
      }
    }
    pending -= bucket.size();
    bucket.clear();
  }
}

// Called for every successor of every expansion, and most calls find no improvement, so the
// test comes first and the rest stays out of line.
inline void GridSearch::relax(int32_t from, int32_t to, const Eigen::Vector3i& xyz, double g,
                              uint32_t arrival_bit, bool keep_ties) {
  const uint32_t open = 2 * run_, closed = 2 * run_ + 1;
  Node& node = nodes_[static_cast<size_t>(to)];
  const bool seen = node.stamp == open || node.stamp == closed;
  if (seen && g >= node.g - kTie && !keep_ties) return;
  if (!seen || g < node.g - kTie) {
    node = {g, open, arrival_bit};
    parent_[static_cast<size_t>(to)] = from;
    push(to, xyz, g);
  } else if (keep_ties && g <= node.g + kTie && !(node.arrival & arrival_bit)) {
    // JPS prunes by arrival direction, so an equally short arrival from another direction must
    // add its successors too, or an optimal continuation can be lost.
    node.arrival |= arrival_bit;
    if (node.stamp == closed) {
      node.stamp = open;
      push(to, xyz, node.g);
    }
  }
}

void GridSearch::push(int32_t cell, const Eigen::Vector3i& xyz, double g) {
  const double f = g + heuristic(xyz.x(), xyz.y(), xyz.z());
  if (f == std::numeric_limits<double>::infinity()) return;  // the goal is unreachable from it
  queue_.push(f, cell);
}

GridSearchResult GridSearch::search(const VoxelMap& map, const Eigen::Vector3i& start,
                                    const Eigen::Vector3i& goal, GridExpansion mode, double time_ms,
                                    int64_t max_expansions, GridHeuristic heuristic, int max_jump,
                                    const Stopwatch* started) {
  const Stopwatch entered;
  const Stopwatch& clock = started ? *started : entered;
  GridSearchResult result;
  max_jump_ = std::max(1, max_jump);
  use_columns_ = heuristic == GridHeuristic::column;
  if (prepared_map_ != &map || (use_columns_ && !prepared_columns_)) copy_map(map, use_columns_);
  prepared_map_ = nullptr;  // one search per prepare_map(): the map may change after this one
  if (++run_ >= std::numeric_limits<uint32_t>::max() / 2 - 1) {  // stamps would wrap
    for (Node& node : nodes_) node.stamp = 0;
    run_ = 1;
  }
  const auto& t = tables();
  auto pad = [&](const Eigen::Vector3i& c) {
    return static_cast<int32_t>((c.x() + 1) +
                                pdims_.x() * ((c.y() + 1) + pdims_.y() * (c.z() + 1)));
  };
  const int32_t s = pad(start);
  goal_ = pad(goal);
  goal_xyz_ = goal + Eigen::Vector3i::Ones();
  if (blocked_[s] || blocked_[goal_]) return result;  // callers check first; keep the core safe
  if (use_columns_) column_distances();
  // A budget the set-up has spent (or a zero one) ends the plan before its first expansion.
  if (max_expansions >= 0 ? max_expansions == 0 : clock.elapsed_ms() > time_ms) {
    result.status = FrontEndStatus::timeout;
    return result;
  }

  const uint32_t open = 2 * run_, closed = 2 * run_ + 1;
  const Eigen::Vector3i start_xyz = start + Eigen::Vector3i::Ones();
  // f rises by at most twice a successor's cost: its g by the cost, and h falls by at most it.
  const double span = 2 * max_jump_ * std::sqrt(3.0) + 1;
  queue_.reset(GridSearch::heuristic(start_xyz.x(), start_xyz.y(), start_xyz.z()), bucket_width_,
               span);
  relax(-1, s, start_xyz, 0.0, kRootBit, false);
  const int32_t plane = pdims_.x() * pdims_.y();
  int32_t n = 0;
  while (queue_.pop(n)) {
    Node& node = nodes_[static_cast<size_t>(n)];
    // A closed cell's entry is stale; an open cell is expanded with its current g whichever of
    // its entries comes first (a later, lower g was pushed into an earlier bucket or on top).
    if (node.stamp != open) continue;
    const int32_t z = n / plane, y = (n - z * plane) / pdims_.x();
    const Eigen::Vector3i xyz(n - z * plane - y * pdims_.x(), y, z);
    // Once the goal is reached, a cell whose f is not below the goal's g cannot lead to a
    // cheaper path; when no cell in the queue can, the goal's g is optimal.
    const Node& target = nodes_[static_cast<size_t>(goal_)];
    if ((target.stamp == open || target.stamp == closed) &&
        node.g + GridSearch::heuristic(xyz.x(), xyz.y(), xyz.z()) >= target.g - kTie) {
      if (queue_.lower_bound() >= target.g - kTie) break;
      continue;
    }
    if (max_expansions >= 0 ? result.expansions >= max_expansions
                            : ((result.expansions & 255) == 0 && clock.elapsed_ms() > time_ms)) {
      result.status = FrontEndStatus::timeout;
      return result;
    }
    node.stamp = closed;
    ++result.expansions;
    const double g = node.g;
    const uint32_t around = blocked_around(n);
    if (mode == GridExpansion::astar) {
      uint32_t blocked_moves = 0;
      for (uint32_t m = around; m; m &= m - 1) blocked_moves |= t.blocked_by[__builtin_ctz(m)];
      for (uint32_t m = ~blocked_moves & kAllDirs; m; m &= m - 1) {
        const int dir = __builtin_ctz(m);
        relax(n, n + off_[dir], xyz + t.d[dir], g + t.cost[dir], 0, false);
        ++result.generated;
      }
    } else if (max_jump_ == 1) {
      // Every successor is the neighbour itself. Their records are fetched together before any
      // is compared: the relaxations' cache misses then overlap instead of queueing behind one
      // another's branches (they were most of the search's time).
      uint32_t blocked_moves = 0;
      for (uint32_t m = around; m; m &= m - 1) blocked_moves |= t.blocked_by[__builtin_ctz(m)];
      const uint32_t succ = jps_successors(around, node.arrival) & ~blocked_moves;
      for (uint32_t m = succ; m; m &= m - 1)
        __builtin_prefetch(&nodes_[static_cast<size_t>(n + off_[__builtin_ctz(m)])]);
      for (uint32_t m = succ; m; m &= m - 1) {
        const int dir = __builtin_ctz(m);
        relax(n, n + off_[dir], xyz + t.d[dir], g + t.cost[dir], 1u << dir, true);
        ++result.generated;
      }
    } else {
      for (uint32_t m = jps_successors(around, node.arrival); m; m &= m - 1) {
        const int dir = __builtin_ctz(m);
        int steps = 0;
        const int32_t j = jump(n, around, dir, goal_, steps);
        if (j < 0) continue;
        relax(n, j, xyz + steps * t.d[dir], g + steps * t.cost[dir], 1u << dir, true);
        ++result.generated;
      }
    }
  }
  const Node& target = nodes_[static_cast<size_t>(goal_)];
  const bool found = target.stamp == open || target.stamp == closed;
  if (!found) return result;  // the reachable region is exhausted: no_path

  result.status = FrontEndStatus::solved;
  result.cost = target.g * resolution_;
  std::vector<Eigen::Vector3i> cells;
  for (int32_t c = goal_; c >= 0; c = parent_[static_cast<size_t>(c)]) {
    const int x = c % pdims_.x(), y = (c / pdims_.x()) % pdims_.y(),
              z = c / (pdims_.x() * pdims_.y());
    cells.emplace_back(x - 1, y - 1, z - 1);
  }
  std::reverse(cells.begin(), cells.end());
  // Merge collinear runs: a cell whose incoming and outgoing directions agree is no turn.
  for (const auto& c : cells) {
    const size_t k = result.cells.size();
    if (k >= 2 && sign(result.cells[k - 1] - result.cells[k - 2]) == sign(c - result.cells[k - 1]))
      result.cells.back() = c;
    else
      result.cells.push_back(c);
  }
  return result;
}

ParamSpec grid_heuristic_param(GridHeuristic default_value) {
  return {"heuristic",
          default_value == GridHeuristic::column ? 0.0 : 1.0,
          0,
          1,
          "column: octile bounded below by the z-projected 2-D distance (exact for full-height "
          "walls); octile: the plain 3-D octile distance",
          true,
          {"column", "octile"}};
}

GridHeuristic grid_heuristic_from(const ParamValues& values) {
  return values.get_choice("heuristic") == "column" ? GridHeuristic::column : GridHeuristic::octile;
}

namespace {

// One per thread, shared by every grid planner the thread makes (the runner makes one per trial).
GridSearch& thread_grid_search() {
  thread_local GridSearch search;
  return search;
}

}  // namespace

void prepare_grid_search(const FrontEndRequest& request, GridHeuristic heuristic) {
  if (request.map && request.map->cell_count() > 0)
    thread_grid_search().prepare_map(*request.map, heuristic);
}

FrontEndResult plan_on_grid(GridExpansion mode, GridHeuristic heuristic, int max_jump,
                            const FrontEndRequest& request) {
  GridSearch& search = thread_grid_search();
  const Stopwatch clock;
  if (auto failed = check_request(request)) {
    search.drop_prepared_map();  // the preparation was for this plan only
    return *failed;
  }
  const VoxelMap& map = *request.map;
  const Problem& problem = request.problem;
  const int64_t cap = request.budget.iterations ? *request.budget.iterations : -1;
  GridSearchResult grid =
      search.search(map, map.to_index(problem.start), map.to_index(problem.goal), mode,
                    request.budget.time_ms, cap, heuristic, max_jump, &clock);
  FrontEndResult result;
  result.status = grid.status;
  result.expansions = grid.expansions;
  if (grid.status == FrontEndStatus::solved) {
    // Start and goal replace their cells' centres; the segments stay inside the swept boxes of
    // the moves, which are free, so every segment is collision free.
    result.path.push_back(problem.start);
    for (size_t k = 1; k + 1 < grid.cells.size(); ++k)
      result.path.push_back(map.to_center(grid.cells[k]));
    result.path.push_back(problem.goal);
    result.length_m = path_length(result.path);
  } else if (grid.status == FrontEndStatus::timeout) {
    result.reason =
        (cap >= 0 ? "expansion budget of " + std::to_string(cap) + " exhausted"
                  : "time budget of " + std::to_string(request.budget.time_ms) + " ms exhausted") +
        (grid.expansions == 0 ? " before the search started" : "");
  } else {
    result.reason = "the goal is not reachable from the start on the inflated grid";
  }
  result.time_ms = clock.elapsed_ms();
  return result;
}

}  // namespace mpb

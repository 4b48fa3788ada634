#include "mpbench/frontend/grid_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "mpbench/core/stopwatch.hpp"

namespace mpb {
namespace {

constexpr int kDirs = 26;
constexpr uint32_t kRootBit = 1u << kDirs;  // the start cell: every direction is a successor
constexpr double kTie = 1e-9;               // cells; equal-cost arrivals within this are ties
// A jump longer than this stops at an ordinary cell, which then becomes a jump point. Extra jump
// points never lose a path (the cell continues with its natural successors), and the bound lets
// the heuristic cut off scans away from the goal: an unbounded 3-D diagonal jump scans a whole
// octant of sub-runs before the open list has any say. 6 was best of 3, 6, 16, 40 on default maps.
constexpr int kMaxJump = 6;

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
    }
  }
};

const DirTables& tables() {
  static const DirTables t;
  return t;
}

// Octile distance in 3-D, in cells: the exact free-space cost under these moves.
double octile(int dx, int dy, int dz) {
  std::array<int, 3> a{std::abs(dx), std::abs(dy), std::abs(dz)};
  std::sort(a.begin(), a.end());  // a[0] <= a[1] <= a[2]
  static const double kS2 = std::sqrt(2.0), kS3 = std::sqrt(3.0);
  return kS3 * a[0] + kS2 * (a[1] - a[0]) + (a[2] - a[1]);
}

// Heap order: lowest f first; among equal f the deeper node (larger g), then the lower index, so
// the order, and with it the path, is the same on every run.
// A function object rather than a function pointer, so the heap operations inline it.
struct After {
  template <typename Open>
  bool operator()(const Open& a, const Open& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.cell > b.cell;
  }
};

Eigen::Vector3i sign(const Eigen::Vector3i& v) {
  return {(v.x() > 0) - (v.x() < 0), (v.y() > 0) - (v.y() < 0), (v.z() > 0) - (v.z() < 0)};
}

}  // namespace

void GridSearch::prepare(const VoxelMap& map, bool project_columns) {
  const Eigen::Vector3i dims = map.dims();
  pdims_ = dims + Eigen::Vector3i::Constant(2);
  resolution_ = map.resolution();
  const size_t n = static_cast<size_t>(pdims_.x()) * pdims_.y() * pdims_.z();
  blocked_.assign(n, 1);
  const size_t columns = static_cast<size_t>(pdims_.x()) * pdims_.y();
  col_free_.assign(project_columns ? columns : 0, 0);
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
  if (g_.size() != n) {
    g_.assign(n, 0);
    parent_.assign(n, -1);
    stamp_.assign(n, 0);
    arrival_.assign(n, 0);
    run_ = 0;
  }
  if (++run_ >= std::numeric_limits<uint32_t>::max() / 2 - 1) {  // stamps would wrap
    std::fill(stamp_.begin(), stamp_.end(), 0);
    run_ = 1;
  }
  heap_.clear();
  const auto& t = tables();
  auto lin = [&](const Eigen::Vector3i& v) {
    return static_cast<int32_t>(v.x() + pdims_.x() * (v.y() + pdims_.y() * v.z()));
  };
  for (int k = 0; k < kDirs; ++k) {
    off_[k] = lin(t.d[k]);
    box_n_[k] = static_cast<uint8_t>(t.box[k].size());
    perp_n_[k] = static_cast<uint8_t>(t.perp[k].size());
    for (size_t b = 0; b < t.box[k].size(); ++b) box_[k][b] = lin(t.box[k][b]);
    for (size_t w = 0; w < t.perp[k].size(); ++w) perp_[k][w] = lin(t.perp[k][w]);
  }
}

bool GridSearch::legal(int32_t n, int dir) const {
  for (int b = 0; b < box_n_[dir]; ++b)
    if (blocked_[n + box_[dir][b]]) return false;
  return true;
}

// n was reached by `dir` from p = n - d. A perpendicular neighbour n + w is forced when the
// parallel move p + w -> n + w is not allowed (p + w or a cell it sweeps is blocked): the parallel
// run that would otherwise reach n + w, and everything beyond it, without passing through n is
// interrupted there, so n must become a jump point.
bool GridSearch::has_forced(int32_t n, int dir) const {
  const int32_t p = n - off_[dir];
  for (int k = 0; k < perp_n_[dir]; ++k)
    if (!blocked_[n + perp_[dir][k]] &&
        (blocked_[p + perp_[dir][k]] || !legal(p + perp_[dir][k], dir)))
      return true;
  return false;
}

// Natural successors are the arrival direction and the directions it contains. A jump point with
// a forced neighbour also takes every direction that does not turn back against the arrival:
// several forced offsets can combine into a diagonal that no single offset's rule names, so the
// forced set is taken whole rather than per offset.
uint32_t GridSearch::jps_successors(int32_t n, uint32_t arrival_mask) const {
  constexpr uint32_t kAll = (1u << kDirs) - 1;
  if (arrival_mask & kRootBit) return kAll;
  const auto& t = tables();
  uint32_t succ = 0;
  for (int dir = 0; dir < kDirs; ++dir) {
    if (!(arrival_mask & (1u << dir))) continue;
    succ |= (1u << dir) | t.subs[dir];
    if (has_forced(n, dir)) succ |= t.ahead[dir];
  }
  return succ;
}

// Steps from n along `dir` until a jump point: the goal, a cell with a forced neighbour, the
// kMaxJump-th cell, or (for diagonals) a cell from which a contained direction reaches one. -1
// when the run is blocked.
int32_t GridSearch::jump(int32_t n, int dir, int32_t goal, int& steps) const {
  const auto& t = tables();
  const int32_t off = off_[dir];
  const uint32_t subs = t.subs[dir];
  steps = 0;
  for (;;) {
    if (!legal(n, dir)) return -1;
    n += off;
    ++steps;
    if (n == goal || has_forced(n, dir) || steps >= kMaxJump) return n;
    for (uint32_t m = subs; m; m &= m - 1) {
      int sub_steps = 0;
      if (jump(n, __builtin_ctz(m), goal, sub_steps) >= 0) return n;
    }
  }
}

double GridSearch::heuristic(int32_t n) const {
  const int column = n % (pdims_.x() * pdims_.y()), z = n / (pdims_.x() * pdims_.y());
  const int x = column % pdims_.x(), y = column / pdims_.x();
  const double h = octile(x - goal_xyz_.x(), y - goal_xyz_.y(), z - goal_xyz_.z());
  if (!use_columns_) return h;
  const double planar = col_dist_[static_cast<size_t>(column)];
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

void GridSearch::push(int32_t cell, double g) {
  const double f = g + heuristic(cell);
  if (f == std::numeric_limits<double>::infinity()) return;  // the goal is unreachable from it
  heap_.push_back({f, g, cell});
  std::push_heap(heap_.begin(), heap_.end(), After{});
}

void GridSearch::relax(int32_t from, int32_t to, double g, uint32_t arrival_bit, bool keep_ties) {
  const uint32_t open = 2 * run_, closed = 2 * run_ + 1;
  if (stamp_[to] != open && stamp_[to] != closed) {
    stamp_[to] = open;
    g_[to] = g;
    parent_[to] = from;
    arrival_[to] = arrival_bit;
    push(to, g);
    return;
  }
  if (g < g_[to] - kTie) {
    g_[to] = g;
    parent_[to] = from;
    arrival_[to] = arrival_bit;
    stamp_[to] = open;
    push(to, g);
  } else if (keep_ties && g <= g_[to] + kTie && !(arrival_[to] & arrival_bit)) {
    // JPS prunes by arrival direction, so an equally short arrival from another direction must
    // add its successors too, or an optimal continuation can be lost.
    arrival_[to] |= arrival_bit;
    if (stamp_[to] == closed) {
      stamp_[to] = open;
      push(to, g_[to]);
    }
  }
}

GridSearchResult GridSearch::search(const VoxelMap& map, const Eigen::Vector3i& start,
                                    const Eigen::Vector3i& goal, GridExpansion mode, double time_ms,
                                    int64_t max_expansions, GridHeuristic heuristic) {
  GridSearchResult result;
  use_columns_ = heuristic == GridHeuristic::column;
  prepare(map, use_columns_);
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

  const Stopwatch clock;
  const uint32_t closed = 2 * run_ + 1;
  relax(-1, s, 0.0, kRootBit, false);
  bool found = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), After{});
    const Open top = heap_.back();
    heap_.pop_back();
    const int32_t n = top.cell;
    if (stamp_[n] == closed || top.g > g_[n] + kTie) continue;  // stale entry
    if (n == goal_) {
      found = true;
      break;
    }
    if (max_expansions >= 0 ? result.expansions >= max_expansions
                            : ((result.expansions & 255) == 0 && clock.elapsed_ms() > time_ms)) {
      result.status = FrontEndStatus::timeout;
      return result;
    }
    stamp_[n] = closed;
    ++result.expansions;
    const double g = g_[n];
    if (mode == GridExpansion::astar) {
      for (int dir = 0; dir < kDirs; ++dir)
        if (legal(n, dir)) relax(n, n + off_[dir], g + t.cost[dir], 0, false);
    } else {
      for (uint32_t m = jps_successors(n, arrival_[n]); m; m &= m - 1) {
        const int dir = __builtin_ctz(m);
        int steps = 0;
        const int32_t j = jump(n, dir, goal_, steps);
        if (j >= 0) relax(n, j, g + steps * t.cost[dir], 1u << dir, true);
      }
    }
  }
  if (!found) return result;  // the reachable region is exhausted: no_path

  result.status = FrontEndStatus::solved;
  result.cost = g_[goal_] * resolution_;
  std::vector<Eigen::Vector3i> cells;
  for (int32_t c = goal_; c >= 0; c = parent_[c]) {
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

FrontEndResult plan_on_grid(GridExpansion mode, GridHeuristic heuristic,
                            const FrontEndRequest& request) {
  thread_local GridSearch search;
  const Stopwatch clock;
  if (auto failed = check_request(request)) return *failed;
  const VoxelMap& map = *request.map;
  const Problem& problem = request.problem;
  const int64_t cap = request.budget.iterations ? *request.budget.iterations : -1;
  GridSearchResult grid =
      search.search(map, map.to_index(problem.start), map.to_index(problem.goal), mode,
                    request.budget.time_ms, cap, heuristic);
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
        cap >= 0 ? "expansion budget of " + std::to_string(cap) + " exhausted"
                 : "time budget of " + std::to_string(request.budget.time_ms) + " ms exhausted";
  } else {
    result.reason = "the goal is not reachable from the start on the inflated grid";
  }
  result.time_ms = clock.elapsed_ms();
  return result;
}

}  // namespace mpb

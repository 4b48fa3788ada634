#pragma once
// Exact Euclidean nearest-neighbour queries on points in R^3 that arrive one at a time: a k-d tree
// grown by insertion, rebuilt balanced whenever an insertion lands too deep. The sampling
// front-ends grow their trees through it instead of OMPL's default GNAT (RRT*: OMPL's
// RRTstar::setNearestNeighbors accepts any structure): on the generated maps RRT* spent about
// 70 % of its instructions in GNAT's queries (docs/frontends-sampling.md), where a k-d tree on
// three coordinates answers the same queries exactly at a fraction of the cost.
//
// Results are exact and deterministic: sorted by distance, ties by insertion order, whatever the
// tree's shape. Removal marks an item (it still splits space but is never reported).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace mpb {

template <typename T>
class PositionKdTree {
 public:
  void clear() {
    nodes_.clear();
    root_ = -1;
    live_ = 0;
    since_rebuild_ = 0;
  }
  std::size_t size() const { return live_; }

  void add(const T& item, const Eigen::Vector3d& p) {
    const auto index = static_cast<int32_t>(nodes_.size());
    nodes_.push_back(Node{p, item, -1, -1, 0, false});
    ++live_;
    if (root_ < 0) {
      root_ = index;
      return;
    }
    int depth = 1;
    for (int32_t at = root_;; ++depth) {
      Node& n = nodes_[static_cast<std::size_t>(at)];
      int32_t& child = p[n.axis] < n.p[n.axis] ? n.left : n.right;
      if (child < 0) {
        child = index;
        nodes_.back().axis = static_cast<uint8_t>((n.axis + 1) % 3);
        break;
      }
      at = child;
    }
    // Points from a growing tree arrive spatially ordered, not at random: keep the depth
    // logarithmic by rebuilding, at most once per quarter of the size added since the last
    // rebuild (amortised O(log n) per insertion).
    if (++since_rebuild_ * 4 >= nodes_.size() &&
        depth > 2 * std::log2(static_cast<double>(nodes_.size())) + 8)
      rebuild();
  }

  // Marks the first live item equal to `item` as removed; false when there is none.
  bool remove(const T& item) {
    for (Node& n : nodes_)
      if (!n.removed && n.item == item) {
        n.removed = true;
        --live_;
        return true;
      }
    return false;
  }

  void list(std::vector<T>& out) const {
    out.clear();
    for (const Node& n : nodes_)
      if (!n.removed) out.push_back(n.item);
  }

  // The nearest live item to q (ties: the earliest inserted); nothing when there is none.
  const T* nearest(const Eigen::Vector3d& q) const {
    int32_t best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    search(q, [&](double d2, int32_t i) {
      if (d2 < best_d2 || (d2 == best_d2 && i < best)) {
        best_d2 = d2;
        best = i;
      }
      return best_d2;
    });
    return best < 0 ? nullptr : &nodes_[static_cast<std::size_t>(best)].item;
  }

  // The k nearest live items to q, nearest first (fewer when there are fewer).
  void nearest_k(const Eigen::Vector3d& q, std::size_t k, std::vector<T>& out) const {
    out.clear();
    if (k == 0 || live_ == 0) return;
    // Max-heap on (squared distance, insertion index): its top is the worst kept candidate.
    std::priority_queue<std::pair<double, int32_t>> best;
    search(q, [&](double d2, int32_t i) {
      if (best.size() < k) {
        best.emplace(d2, i);
      } else if (std::make_pair(d2, i) < best.top()) {
        best.pop();
        best.emplace(d2, i);
      }
      return best.size() < k ? std::numeric_limits<double>::infinity() : best.top().first;
    });
    out.resize(best.size());
    for (std::size_t j = best.size(); j-- > 0; best.pop())
      out[j] = nodes_[static_cast<std::size_t>(best.top().second)].item;
  }

  // Every live item within `radius` of q (inclusive), nearest first.
  void nearest_r(const Eigen::Vector3d& q, double radius, std::vector<T>& out) const {
    out.clear();
    std::vector<std::pair<double, int32_t>> found;
    const double r2 = radius * radius;
    search(q, [&](double d2, int32_t i) {
      if (d2 <= r2) found.emplace_back(d2, i);
      return r2;
    });
    std::sort(found.begin(), found.end());
    for (const auto& f : found) out.push_back(nodes_[static_cast<std::size_t>(f.second)].item);
  }

 private:
  struct Node {
    Eigen::Vector3d p;
    T item;
    int32_t left, right;
    uint8_t axis;
    bool removed;
  };

  // Depth-first, near side first. `visit(d2, index)` sees every live node that may matter and
  // returns the current squared search bound; the far side of a split is skipped when the split
  // plane lies beyond it. The bound is inclusive (a point exactly on it is visited), so radius
  // queries keep boundary points. (Tracking the full distance to each region, Arya and Mount's
  // refinement, measured no cheaper on RRT*'s trees.)
  template <typename Visit>
  void search(const Eigen::Vector3d& q, Visit&& visit) const {
    double bound = std::numeric_limits<double>::infinity();
    // (node, squared distance from q to the split plane that bounds its region)
    std::vector<std::pair<int32_t, double>> stack;
    if (root_ >= 0) stack.emplace_back(root_, 0.0);
    while (!stack.empty()) {
      const auto [at, gap2] = stack.back();
      stack.pop_back();
      if (gap2 > bound) continue;
      const Node& n = nodes_[static_cast<std::size_t>(at)];
      if (!n.removed) {
        const double dx = q[0] - n.p[0], dy = q[1] - n.p[1], dz = q[2] - n.p[2];
        bound = visit(dx * dx + dy * dy + dz * dz, at);
      }
      const double diff = q[n.axis] - n.p[n.axis];
      const int32_t near = diff < 0 ? n.left : n.right;
      const int32_t far = diff < 0 ? n.right : n.left;
      if (far >= 0 && diff * diff <= bound) stack.emplace_back(far, diff * diff);  // after near
      if (near >= 0) stack.emplace_back(near, 0.0);
    }
  }

  // Balanced by median splits over the live items, keeping each item's insertion index order
  // for ties (removed items are dropped, so indices are renumbered in the same order).
  void rebuild() {
    std::vector<Node> live;
    live.reserve(live_);
    for (const Node& n : nodes_)
      if (!n.removed) live.push_back(n);
    since_rebuild_ = 0;
    std::vector<int32_t> order(live.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int32_t>(i);
    nodes_ = std::move(live);
    for (Node& n : nodes_) n.left = n.right = -1;
    root_ = build(order.begin(), order.end(), 0);
  }

  int32_t build(std::vector<int32_t>::iterator lo, std::vector<int32_t>::iterator hi, int axis) {
    if (lo == hi) return -1;
    auto mid = lo + (hi - lo) / 2;
    std::nth_element(lo, mid, hi, [&](int32_t a, int32_t b) {
      const auto& pa = nodes_[static_cast<std::size_t>(a)].p;
      const auto& pb = nodes_[static_cast<std::size_t>(b)].p;
      return pa[axis] < pb[axis];
    });
    // Equal coordinates must all go right of the split (insertion sends ties right): move the
    // first of the equal keys to the middle.
    const double key = nodes_[static_cast<std::size_t>(*mid)].p[axis];
    auto first_equal = std::partition(
        lo, mid, [&](int32_t a) { return nodes_[static_cast<std::size_t>(a)].p[axis] < key; });
    std::iter_swap(first_equal, mid);
    mid = first_equal;
    Node& n = nodes_[static_cast<std::size_t>(*mid)];
    n.axis = static_cast<uint8_t>(axis);
    const int next = (axis + 1) % 3;
    const int32_t left = build(lo, mid, next);
    const int32_t right = build(mid + 1, hi, next);
    Node& m = nodes_[static_cast<std::size_t>(*mid)];
    m.left = left;
    m.right = right;
    return *mid;
  }

  std::vector<Node> nodes_;
  int32_t root_ = -1;
  std::size_t live_ = 0;
  std::size_t since_rebuild_ = 0;
};

}  // namespace mpb

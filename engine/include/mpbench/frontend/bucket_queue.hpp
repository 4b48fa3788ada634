#pragma once
// The open list of the grid search: a ring of buckets of width `width` on f (Dial's queue for
// real-valued keys). Push and pop are O(1); a binary heap of the ~10^5 open cells of a hard
// default-map problem spent most of the search's time in cache misses on sift-down.
//
// Order: the lowest non-empty bucket first, last in first out inside a bucket (the most recently
// pushed cell tends to be the deepest, which is the tie-break a best-first grid search wants).
// Entries of one bucket are not sorted, so a cell may be popped up to `width` before a cell of
// lower f. The search stays exact by correcting labels: a cell reached again with a lower g is
// reopened, and the search ends only when the lowest bucket cannot hold an f below the best goal
// cost (see GridSearch::search).
//
// A pushed f is expected within `span` of the current bucket's lower bound (for a consistent
// heuristic, f grows by at most twice the move's cost); a larger f wraps into an earlier bucket,
// which only changes the order. An f below the bound (a closed cell reopened for an equally short
// arrival) goes onto a stack that is served before every bucket, so lower_bound() stays true.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mpb {

// Entries are bare cell indices (4 bytes): the search reads a popped cell's g from the cell's own
// record, and a cell's current g is the one to expand it with, so nothing else is stored.
class BucketQueue {
 public:
  // Empties the queue for keys >= f_min; keeps the buckets' storage.
  void reset(double f_min, double width, double span) {
    const size_t ring = static_cast<size_t>(std::ceil(span / width)) + 2;
    if (buckets_.size() < ring) buckets_.resize(ring);
    for (auto& bucket : buckets_) bucket.clear();
    below_.clear();
    ring_ = ring;
    base_ = f_min;
    inverse_width_ = 1.0 / width;
    width_ = width;
    current_ = 0;
    size_ = 0;
  }

  void push(double f, int32_t cell) {
    const double offset = (f - base_) * inverse_width_;
    if (!(offset >= static_cast<double>(current_))) {
      below_.push_back(cell);
      return;
    }
    buckets_[static_cast<uint64_t>(offset) % ring_].push_back(cell);
    ++size_;
  }

  // The entry pushed last below the bound, else the one pushed last into the lowest non-empty
  // bucket; false when the queue is empty.
  bool pop(int32_t& cell) {
    if (!below_.empty()) {
      cell = below_.back();
      below_.pop_back();
      return true;
    }
    if (size_ == 0) return false;
    while (buckets_[current_ % ring_].empty()) ++current_;
    std::vector<int32_t>& bucket = buckets_[current_ % ring_];
    cell = bucket.back();
    bucket.pop_back();
    --size_;
    return true;
  }

  // Every entry in the queue has f at or above this.
  double lower_bound() const {
    return below_.empty() ? base_ + static_cast<double>(current_) * width_ : -INFINITY;
  }
  bool empty() const { return size_ == 0 && below_.empty(); }

 private:
  std::vector<std::vector<int32_t>> buckets_;
  std::vector<int32_t> below_;
  size_t ring_ = 1;
  double base_ = 0, inverse_width_ = 1, width_ = 1;
  uint64_t current_ = 0;  // absolute index of the lowest bucket that may be non-empty
  size_t size_ = 0;       // entries in the buckets
};

}  // namespace mpb

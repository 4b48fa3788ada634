// PositionKdTree answers exactly what a brute-force scan answers (sorted by distance, ties by
// insertion order), for random points, points inserted in sorted order (which forces rebuilds),
// duplicates, and after removals.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "mpbench/core/rng.hpp"
#include "mpbench/frontend/position_kd_tree.hpp"

namespace mpb {
namespace {

double squared_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

struct Reference {
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> removed;
  // Indices of the live points by (squared distance, index).
  std::vector<int> ranked(const Eigen::Vector3d& q) const {
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < static_cast<int>(points.size()); ++i)
      if (!removed[i]) all.emplace_back(squared_distance(q, points[i]), i);
    std::sort(all.begin(), all.end());
    std::vector<int> out;
    for (const auto& a : all) out.push_back(a.second);
    return out;
  }
};

void expect_same_answers(const PositionKdTree<int>& tree, const Reference& ref, Rng& rng) {
  std::vector<int> got;
  for (int trial = 0; trial < 60; ++trial) {
    // Queries inside and around the points' box, and exactly at stored points.
    Eigen::Vector3d q = rng.uniform_in_box({-2, -2, -2}, {12, 7, 7});
    if (trial % 5 == 0 && !ref.points.empty())
      q = ref.points[static_cast<size_t>(
          rng.uniform_int(0, static_cast<int>(ref.points.size()) - 1))];
    const std::vector<int> ranked = ref.ranked(q);
    const int* nearest = tree.nearest(q);
    if (ranked.empty()) {
      EXPECT_EQ(nearest, nullptr);
      continue;
    }
    ASSERT_NE(nearest, nullptr);
    EXPECT_EQ(*nearest, ranked.front());
    for (size_t k : {size_t{1}, size_t{7}, size_t{40}, ranked.size() + 3}) {
      tree.nearest_k(q, k, got);
      const std::vector<int> want(ranked.begin(),
                                  ranked.begin() + static_cast<long>(std::min(k, ranked.size())));
      EXPECT_EQ(got, want) << "k " << k;
    }
    for (double r : {0.0, 0.3, 1.0, 2.5}) {
      tree.nearest_r(q, r, got);
      std::vector<int> want;
      for (int i : ranked)
        if (squared_distance(q, ref.points[static_cast<size_t>(i)]) <= r * r) want.push_back(i);
      EXPECT_EQ(got, want) << "r " << r;
    }
  }
}

void insert(PositionKdTree<int>& tree, Reference& ref, const Eigen::Vector3d& p) {
  tree.add(static_cast<int>(ref.points.size()), p);
  ref.points.push_back(p);
  ref.removed.push_back(false);
}

TEST(PositionKdTree, RandomPointsGiveTheBruteForceAnswers) {
  Rng rng(3);
  PositionKdTree<int> tree;
  Reference ref;
  expect_same_answers(tree, ref, rng);  // empty
  for (int n : {1, 10, 200, 3000}) {
    while (static_cast<int>(ref.points.size()) < n)
      insert(tree, ref, rng.uniform_in_box({0, 0, 0}, {10, 5, 5}));
    EXPECT_EQ(tree.size(), ref.points.size());
    expect_same_answers(tree, ref, rng);
  }
}

TEST(PositionKdTree, SortedInsertionsAndDuplicatesGiveTheBruteForceAnswers) {
  Rng rng(4);
  PositionKdTree<int> tree;
  Reference ref;
  // A tree growing outward along x, as a planner's tree does, plus exact duplicates and points
  // sharing a coordinate with a split.
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d p(0.005 * i, rng.uniform() * 5, 2.5);
    if (i % 7 == 0 && !ref.points.empty()) p = ref.points[static_cast<size_t>(i / 2)];
    insert(tree, ref, p);
  }
  expect_same_answers(tree, ref, rng);
}

TEST(PositionKdTree, RemovedItemsAreNeverReported) {
  Rng rng(5);
  PositionKdTree<int> tree;
  Reference ref;
  for (int i = 0; i < 500; ++i) insert(tree, ref, rng.uniform_in_box({0, 0, 0}, {10, 5, 5}));
  for (int i = 0; i < 500; i += 3) {
    EXPECT_TRUE(tree.remove(i));
    ref.removed[static_cast<size_t>(i)] = true;
  }
  EXPECT_FALSE(tree.remove(0));  // already removed
  EXPECT_EQ(tree.size(), 500u - 167u);
  std::vector<int> listed;
  tree.list(listed);
  EXPECT_EQ(listed.size(), tree.size());
  expect_same_answers(tree, ref, rng);
  // And insertions after removals (a rebuild drops the removed items) stay exact.
  for (int i = 0; i < 1500; ++i) insert(tree, ref, Eigen::Vector3d(0.01 * i, 1, 1));
  expect_same_answers(tree, ref, rng);
}

}  // namespace
}  // namespace mpb

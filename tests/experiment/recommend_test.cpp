// The planner recommendation: nearest maps in scaled ECS space, pooled pair outcomes, Wilson
// ranking, and independence from row order.
#include "mpbench/experiment/recommend.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace mpb {
namespace {

MapPairOutcome outcome(int64_t map, Eigen::Vector3d ecs, const std::string& fe, int64_t trials,
                       int64_t successes, double compute_each = 10) {
  MapPairOutcome o;
  o.map_id = map;
  o.map_kind = "maze";
  o.ecs = ecs;
  o.frontend = fe;
  o.backend = "gcopter";
  o.trials = trials;
  o.successes = successes;
  o.compute_ms = compute_each * static_cast<double>(successes);
  o.compute_n = successes;
  o.duration_s = 2.0 * static_cast<double>(successes);
  o.duration_n = successes;
  return o;
}

TEST(Recommend, WilsonLowerBoundMatchesTheClosedForm) {
  EXPECT_EQ(wilson_lower(0, 0), 0);
  EXPECT_NEAR(wilson_lower(8, 10), 0.4902, 5e-5);  // textbook value for 8 of 10 at 95 %
  EXPECT_NEAR(wilson_lower(0, 10), 0, 1e-12);
  EXPECT_GT(wilson_lower(40, 40), wilson_lower(2, 2));  // more evidence ranks higher
  EXPECT_LT(wilson_lower(2, 2), 1.0);
}

// Density varies little and structure a lot across these maps: unscaled, the structure axis
// would decide every distance; scaled by each spread, the density difference counts as much.
TEST(Recommend, NeighboursAreNearestInScaledEcsAndPairsPoolOnlyThem) {
  std::vector<MapPairOutcome> rows;
  // map: (density, clutter, structure)
  const Eigen::Vector3d a(0.10, 0.5, 0.20), b(0.10, 0.5, 0.80), c(0.20, 0.5, 0.25),
      d(0.20, 0.5, 0.85);
  rows.push_back(outcome(1, a, "jps", 10, 10, 5));
  rows.push_back(outcome(1, a, "rrtstar", 10, 4, 50));
  rows.push_back(outcome(2, b, "jps", 10, 0));
  rows.push_back(outcome(2, b, "rrtstar", 10, 10));
  rows.push_back(outcome(3, c, "jps", 10, 2));
  rows.push_back(outcome(3, c, "rrtstar", 10, 9, 30));
  rows.push_back(outcome(4, d, "jps", 10, 10));
  rows.push_back(outcome(4, d, "rrtstar", 10, 10));
  // Target next to map 1 in structure: unscaled, map 3 (same structure band) would be nearer
  // than map 2; with density scaled by its small spread, map 3 is far too.
  const Recommendation r = recommend_pairs({0.10, 0.5, 0.22}, rows, 2);
  ASSERT_EQ(r.neighbours.size(), 2u);
  EXPECT_EQ(r.neighbours[0].map_id, 1);
  EXPECT_NEAR(r.neighbours[0].distance, 0.02 / r.scale.z(), 1e-12);
  EXPECT_NEAR(r.scale.x(), 0.05, 1e-12);  // population sd of {0.1, 0.1, 0.2, 0.2}
  EXPECT_NEAR(r.scale.y(), 1.0, 1e-12);   // constant clutter keeps unit scale
  EXPECT_EQ(r.neighbours[1].map_id, 2);   // 0.58 / sd_s ~ 1.9 beats 0.1 / 0.05 = 2 (and more)
  EXPECT_DOUBLE_EQ(r.radius, r.neighbours[1].distance);
  ASSERT_EQ(r.pairs.size(), 2u);
  // Pooled over maps 1 and 2: rrtstar 14 of 20, jps 10 of 20.
  EXPECT_EQ(r.pairs[0].frontend, "rrtstar");
  EXPECT_EQ(r.pairs[0].successes, 14);
  EXPECT_EQ(r.pairs[0].trials, 20);
  EXPECT_EQ(r.pairs[0].maps, 2);
  EXPECT_NEAR(*r.pairs[0].mean_compute_ms, (4 * 50.0 + 10 * 10.0) / 14, 1e-12);
  EXPECT_NEAR(r.pairs[0].success_lower, wilson_lower(14, 20), 1e-15);
  EXPECT_EQ(r.pairs[1].frontend, "jps");
  EXPECT_EQ(r.pairs[1].successes, 10);
  EXPECT_FALSE(r.pairs[1].mean_jerk.has_value());  // no trial reported one
}

TEST(Recommend, EqualEvidenceRanksByComputeTimeAndRowOrderDoesNotMatter) {
  const Eigen::Vector3d e(0.1, 0.2, 0.3);
  std::vector<MapPairOutcome> rows = {
      outcome(1, e, "slow", 10, 9, 80), outcome(1, e, "fast", 10, 9, 20),
      outcome(2, e, "never", 10, 0), outcome(2, e, "fast", 10, 9, 20),
      outcome(2, e, "slow", 10, 9, 80)};
  const Recommendation r = recommend_pairs(e, rows, 5);
  ASSERT_EQ(r.pairs.size(), 3u);
  EXPECT_EQ(r.pairs[0].frontend, "fast");
  EXPECT_EQ(r.pairs[1].frontend, "slow");
  EXPECT_EQ(r.pairs[2].frontend, "never");
  EXPECT_FALSE(r.pairs[2].mean_compute_ms.has_value());
  std::mt19937 rng(3);
  for (int shuffle = 0; shuffle < 5; ++shuffle) {
    std::shuffle(rows.begin(), rows.end(), rng);
    EXPECT_EQ(to_json(recommend_pairs(e, rows, 1), 1), to_json(recommend_pairs(e, rows, 1), 1));
    EXPECT_EQ(recommend_pairs(e, rows, 1).neighbours[0].map_id, 1);  // tie: the lower id
  }
}

TEST(Recommend, NoResultsGiveAnEmptyAnswer) {
  const Recommendation r = recommend_pairs({0.1, 0.1, 0.1}, {}, 20);
  EXPECT_TRUE(r.neighbours.empty());
  EXPECT_TRUE(r.pairs.empty());
  EXPECT_EQ(to_json(r, 20)["pairs"], nlohmann::json::array());
}

}  // namespace
}  // namespace mpb

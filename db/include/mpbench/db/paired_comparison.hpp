#pragma once
// Two planner pairs compared on the same problems (GET /api/experiments/{id}/paired): the
// problems (map, start/goal pair) both attempted, their success as a 2 x 2 table (for McNemar's
// test), and on the problems both solved, which was better on a metric (win / tie / loss, for
// the sign test) with the paired values for a scatter. Counts are over every common problem;
// the scatter's points are a deterministic sample of `max_points` when there are more.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct PlannerPair {
  std::string frontend, backend;
};

struct PairedQuery {
  PlannerPair a, b;
  std::string metric = "total_ms";  // a plot metric (plot_metrics.hpp); lower is better
  std::string map_kind;             // empty: every kind
  // Values within this fraction of the larger one are a tie: |a - b| <= tie * max(|a|, |b|).
  double tie = 0.01;
  int64_t max_points = 2000;
};

// A problem's rank key for the scatter's sample, uniform in [0, 1): a hash of its identity. The
// sample is the max_points problems with the smallest keys, so a problem once shown stays shown
// as trials arrive until enough problems with smaller keys push it out.
double paired_sample_key(const std::string& map_uid, int64_t problem_index);

// {"a": {frontend, backend}, "b": {...}, "metric", "unit", "metrics" (the choices), "tie",
// "problems": common problems, "success": {"both", "a_only", "b_only", "neither"}, "compared":
// problems both solved with the metric on both, "a_better", "ties", "b_better", "points":
// {"sampled", "a": [...], "b": [...], "map_id": [...], "a_trial": [...], "b_trial": [...],
// "outcome": ["a" | "tie" | "b", ...]}}. The metric must be known (the caller checks with
// find_plot_metric).
nlohmann::json paired_comparison(Connection& c, int64_t experiment_id, const PairedQuery& q);

}  // namespace mpb::db

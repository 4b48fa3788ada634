#pragma once
// Distributions of the plot metrics (plot_metrics.hpp) per planner pair, for box plots, violins
// and ECDFs (GET /api/experiments/{id}/distributions). The server aggregates: whatever the
// number of trials, a group's values travel as a quantile sketch of at most kSketchSize numbers,
// exact (every value) for small groups. docs/web.md, "Distributions", says how the dashboard
// draws them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/plot_metrics.hpp"
#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

// Quantiles at p = 0, 0.005, ..., 1: the quartiles (p = 0.25, 0.5, 0.75) are among them.
constexpr size_t kSketchSize = 201;

struct QuantileSketch {
  int64_t n = 0;      // values in the sample
  double mean = 0;    // exact mean of all n (0 when n = 0)
  bool exact = true;  // `values` holds every value, sorted; else the quantiles below
  // exact: the n sorted values. Otherwise the sample's quantiles at p_i = i / (size - 1),
  // i = 0 .. size - 1 (quantile_sorted), so values[0] is the minimum and values.back() the
  // maximum, and any quantile at a p_i is exactly the sample's.
  std::vector<double> values;
};

// The p-quantile of sorted values by linear interpolation between order statistics
// (Hyndman and Fan's type 7, the default of R and NumPy): h = (n - 1) p, x[floor h] +
// (h - floor h)(x[floor h + 1] - x[floor h]). Needs a non-empty sample.
double quantile_sorted(const std::vector<double>& sorted, double p);

// Sorts `values` and keeps all of them when there are at most `size`, else `size` quantiles.
QuantileSketch sketch_of(std::vector<double> values, size_t size = kSketchSize);
nlohmann::json to_json(const QuantileSketch& s);

// One plot metric's distribution over the experiment's trials that pass `f` (paging ignored):
// {"metric", "unit", "description", "sketch_size", "metrics": [every metric's {name, unit,
// description}], "groups": [{"frontend", "backend", "trials", "successes", "ok": sketch of the
// successful trials' values, "failed": sketch of the failed trials' values (where the metric was
// measured)}...]}. Groups are in order of first appearance (by trial id), as in the summary. One
// metric per scan: its values alone are held (8 bytes a trial), not every metric's.
nlohmann::json metric_distribution(Connection& c, int64_t experiment_id, const TrialFilter& f,
                                   const PlotMetric& metric);

}  // namespace mpb::db

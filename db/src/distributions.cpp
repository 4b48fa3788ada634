#include "mpbench/db/distributions.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "mpbench/db/plot_metrics.hpp"
#include "mpbench/db/trial_filter_sql.hpp"

namespace mpb::db {

double quantile_sorted(const std::vector<double>& sorted, double p) {
  const double h = static_cast<double>(sorted.size() - 1) * std::clamp(p, 0.0, 1.0);
  const auto lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

QuantileSketch sketch_of(std::vector<double> values, size_t size) {
  QuantileSketch s;
  s.n = static_cast<int64_t>(values.size());
  if (values.empty()) return s;
  long double sum = 0;
  for (double v : values) sum += v;
  s.mean = static_cast<double>(sum / static_cast<long double>(values.size()));
  std::sort(values.begin(), values.end());
  if (values.size() <= size || size < 2) {
    s.values = std::move(values);
    return s;
  }
  s.exact = false;
  s.values.reserve(size);
  for (size_t i = 0; i < size; ++i)
    s.values.push_back(
        quantile_sorted(values, static_cast<double>(i) / static_cast<double>(size - 1)));
  return s;
}

nlohmann::json to_json(const QuantileSketch& s) {
  return {{"n", s.n},
          {"mean", s.n ? nlohmann::json(s.mean) : nlohmann::json(nullptr)},
          {"exact", s.exact},
          {"values", s.values}};
}

namespace {

struct PairValues {
  int64_t first_id = 0;  // the pair's first trial: groups are listed in that order
  std::string frontend, backend;
  int64_t trials = 0, successes = 0;
  std::vector<double> ok, failed;  // the successful and the failed trials' values
};

}  // namespace

nlohmann::json metric_distribution(Connection& c, int64_t experiment_id, const TrialFilter& f,
                                   const PlotMetric& metric) {
  // No ORDER BY: every column read is in the summary's covering index, so SQLite scans that
  // (in index order) and never touches the rows; the groups are ordered by first id after.
  Statement st(c, "SELECT id, frontend, backend, success, " + metric.sql + " FROM trials" +
                      trial_filter_where(f));
  bind_trial_filter(st, experiment_id, f);

  std::vector<PairValues> pairs;  // in order of first appearance
  std::map<std::pair<std::string, std::string>, size_t> index;
  while (st.step()) {
    const int64_t id = st.int64(0);
    auto key = std::make_pair(st.text(1), st.text(2));
    auto [it, fresh] = index.emplace(key, pairs.size());
    if (fresh) pairs.push_back({id, key.first, key.second, 0, 0, {}, {}});
    PairValues& p = pairs[it->second];
    p.first_id = std::min(p.first_id, id);
    const bool success = st.int64(3) != 0;
    ++p.trials;
    p.successes += success ? 1 : 0;
    if (st.is_null(4)) continue;
    const double v = st.real(4);
    if (std::isfinite(v)) (success ? p.ok : p.failed).push_back(v);
  }

  std::sort(pairs.begin(), pairs.end(),
            [](const PairValues& a, const PairValues& b) { return a.first_id < b.first_id; });
  nlohmann::json groups = nlohmann::json::array();
  for (auto& p : pairs)
    groups.push_back({{"frontend", p.frontend},
                      {"backend", p.backend},
                      {"trials", p.trials},
                      {"successes", p.successes},
                      {"ok", to_json(sketch_of(std::move(p.ok)))},
                      {"failed", to_json(sketch_of(std::move(p.failed)))}});
  return {{"metric", metric.name},
          {"unit", metric.unit},
          {"description", metric.description},
          {"sketch_size", kSketchSize},
          {"metrics", plot_metrics_json()},  // for the page's selector
          {"groups", std::move(groups)}};
}

}  // namespace mpb::db

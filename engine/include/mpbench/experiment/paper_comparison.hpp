#pragma once
// Our results beside the paper's (paper_reference.hpp): every cell of Table I as our success
// rate with its 95 % Wilson interval and the paper's rate, marked "below" when the whole
// interval lies under the paper's number, "above" when it lies over it, "consistent" otherwise
// (the paper's rates are treated as fixed reference values); Table II's means side by side.
// Input is the summary of summary.hpp (the shape of GET /api/experiments/{id}/summary), so the
// CLI's `reproduce`, the server and the dashboard compare the same way.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/experiment/wilson.hpp"

namespace mpb {

enum class PaperMark { below, consistent, above, no_data };
const char* to_string(PaperMark mark);

struct RateComparison {
  std::string column;  // "frontend", or a back-end: "gcopter", "altro"
  int64_t successes = 0, trials = 0;
  std::optional<double> ours;  // nothing when we have no trials for the cell
  WilsonInterval interval;
  double paper = 0;
  PaperMark mark = PaperMark::no_data;
};

struct SuccessComparisonRow {
  std::string map_kind, frontend;
  std::vector<RateComparison> cells;  // front-end, GCOPTER, ALTRO
};

struct MetricComparison {
  std::string metric;   // total_ms, duration_s, jerk, tracking_cm, rpm3_1e10 (or frontend_ms)
  std::string backend;  // "" for the front-end's own time
  std::optional<double> ours;
  double paper = 0;
  int64_t runs = 0;  // our successful runs the mean is over
};

struct PerformanceComparisonRow {
  std::string frontend;
  std::vector<MetricComparison> metrics;
};

struct PaperComparison {
  std::string citation;
  std::vector<SuccessComparisonRow> success;              // the paper's Table I rows
  std::vector<PerformanceComparisonRow> performance;      // the paper's Table II rows
  int below = 0, consistent = 0, above = 0, no_data = 0;  // Table I cells by mark
};

PaperComparison compare_with_paper(const nlohmann::json& summary);
nlohmann::json to_json(const PaperComparison& comparison);
// Two Markdown tables with a legend: "**12.3** [10.1, 14.9] ▼" is below the paper.
std::string to_markdown(const PaperComparison& comparison);

}  // namespace mpb

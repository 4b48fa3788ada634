#pragma once
// The quantities the dashboard's plots show (distributions, paired comparisons), each as an SQL
// expression over the trials table. Derived from the trial record's field table: the total
// compute time (front-end + corridor + back-end, as in Table II), then every field of role
// `timing` (front-end, corridor and back-end wall-clock times) and every field of role `mean`
// (the Table II metrics: duration, jerk, tracking error, energy). A metric added to the record
// with one of those roles appears in the plots with no change here.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace mpb::db {

struct PlotMetric {
  std::string name;         // "total_ms", "frontend_ms", "duration_s", ...
  std::string unit;         // "ms", "s", "m^2/s^5", ...
  std::string description;  // from the field table
  std::string sql;          // the value of one row of `trials`; NULL where it was not measured
};

const std::vector<PlotMetric>& plot_metrics();
const PlotMetric* find_plot_metric(std::string_view name);
// "total_ms, frontend_ms, ..." for error messages.
std::string plot_metric_names();
// [{name, unit, description}...]: the choices the dashboard offers.
nlohmann::json plot_metrics_json();

}  // namespace mpb::db

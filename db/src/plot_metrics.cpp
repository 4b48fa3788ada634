#include "mpbench/db/plot_metrics.hpp"

#include <variant>

#include "mpbench/experiment/trial_record.hpp"

namespace mpb::db {

const std::vector<PlotMetric>& plot_metrics() {
  static const std::vector<PlotMetric> metrics = [] {
    // NULL when no stage ran (a map or problem failure), else the time the stages that ran took.
    std::vector<PlotMetric> out = {
        {"total_ms", "ms", "total compute time: front-end + corridor + back-end",
         "(CASE WHEN COALESCE(frontend_ms, corridor_ms, backend_ms) IS NULL THEN NULL ELSE "
         "COALESCE(frontend_ms, 0) + COALESCE(corridor_ms, 0) + COALESCE(backend_ms, 0) END)"}};
    for (FieldRole role : {FieldRole::timing, FieldRole::mean})
      for (const auto& f : trial_fields())
        if (f.role == role && std::holds_alternative<OptReal TrialRecord::*>(f.member))
          out.push_back({std::string(f.name), std::string(f.unit), std::string(f.description),
                         std::string(f.name)});
    return out;
  }();
  return metrics;
}

const PlotMetric* find_plot_metric(std::string_view name) {
  for (const auto& m : plot_metrics())
    if (m.name == name) return &m;
  return nullptr;
}

std::string plot_metric_names() {
  std::string out;
  for (const auto& m : plot_metrics()) out += (out.empty() ? "" : ", ") + m.name;
  return out;
}

nlohmann::json plot_metrics_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : plot_metrics())
    out.push_back({{"name", m.name}, {"unit", m.unit}, {"description", m.description}});
  return out;
}

}  // namespace mpb::db

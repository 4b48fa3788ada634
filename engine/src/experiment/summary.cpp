#include "mpbench/experiment/summary.hpp"

#include <cstdio>
#include <sstream>

namespace mpb {
namespace {

using json = nlohmann::json;

std::string percent(const json& v) {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * v.get<double>());
  return buf;
}

std::string fixed(const json& v, const char* format) {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v.get<double>());
  return buf;
}

void cell(std::ostringstream& os, const std::string& s, int width) {
  os << s;
  for (int i = static_cast<int>(s.size()); i < width; ++i) os << ' ';
}

}  // namespace

std::string format_summary_text(const nlohmann::json& summary) {
  std::ostringstream os;
  const auto backends = summary.value("backends", std::vector<std::string>{});
  os << "Table I: planning success rate (" << summary.value("trials", 0) << " trials)\n";
  cell(os, "map", 10);
  cell(os, "front-end", 12);
  cell(os, "runs", 7);
  cell(os, "front-end", 11);
  for (const auto& be : backends) cell(os, be, 11);
  os << "\n";
  for (const auto& row : summary["success"]) {
    cell(os, row["map_kind"].get<std::string>(), 10);
    cell(os, row["frontend"].get<std::string>(), 12);
    cell(os, std::to_string(row["runs"].get<size_t>()), 7);
    cell(os, percent(row["frontend_success"]), 11);
    for (const auto& be : backends) cell(os, percent(row["total_success"].value(be, json())), 11);
    os << "\n";
  }
  // The paper's definitions (docs/simulator.md): jerk^2 = int |j|^2 dt (m^2/s^5), track = time
  // mean of |p - p_ref| (cm), RPM3 = int sum w^3 dt with w in rad/s (x 1e10).
  os << "\nTable II: performance over successful runs (means; jerk^2 = int |j|^2 dt, track = mean "
        "|p - p_ref|, RPM3 = int sum w^3 dt in rad/s)\n";
  cell(os, "front-end", 12);
  cell(os, "fe ms", 9);
  for (const char* metric : {"total ms", "traj s", "jerk^2", "track cm", "RPM3 1e10"})
    for (const auto& be : backends) cell(os, std::string(metric) + " " + be.substr(0, 3), 16);
  os << "\n";
  for (const auto& row : summary["performance"]) {
    cell(os, row["frontend"].get<std::string>(), 12);
    cell(os, fixed(row["frontend_ms"], "%.1f"), 9);
    const json& per = row["backends"];
    auto metric = [&](const char* key, const char* format, double scale) {
      for (const auto& be : backends) {
        json v = per.contains(be) ? per[be].value(key, json()) : json();
        if (v.is_number()) v = v.get<double>() * scale;
        cell(os, fixed(v, format), 16);
      }
    };
    metric("total_ms", "%.1f", 1);
    metric("duration_s", "%.2f", 1);
    metric("jerk_integral", "%.2f", 1);
    metric("tracking_error_m", "%.2f", 100);
    metric("rotor_cubed_integral", "%.2f", 1e-10);
    os << "\n";
  }
  if (!summary["failures"].empty()) {
    os << "\nFailures (stage, reason, pair, count)\n";
    for (const auto& f : summary["failures"])
      os << "  " << f["stage"].get<std::string>() << "  " << f["reason"].get<std::string>() << "  "
         << f["frontend"].get<std::string>() << "+" << f["backend"].get<std::string>() << "  "
         << f["count"].get<size_t>() << "\n";
  }
  return os.str();
}

}  // namespace mpb

#include "mpbench/experiment/summary.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

namespace mpb {
namespace {

using json = nlohmann::json;

// Names in order of first appearance.
class Ordered {
 public:
  void add(const std::string& name) {
    if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

struct Mean {
  double sum = 0;
  size_t n = 0;
  void add(const json& v) {
    if (v.is_number()) {
      sum += v.get<double>();
      ++n;
    }
  }
  json value() const { return n ? json(sum / static_cast<double>(n)) : json(nullptr); }
};

double number_or_zero(const json& line, const char* key) {
  const auto it = line.find(key);
  return it != line.end() && it->is_number() ? it->get<double>() : 0.0;
}

bool flag(const json& line, const char* key) {
  const auto it = line.find(key);
  return it != line.end() && it->is_boolean() && it->get<bool>();
}

std::string text(const json& line, const char* key) {
  const auto it = line.find(key);
  return it != line.end() && it->is_string() ? it->get<std::string>() : "";
}

}  // namespace

nlohmann::json summarize_lines(const std::vector<nlohmann::json>& lines) {
  Ordered kinds, frontends, backends;
  for (const auto& l : lines) {
    kinds.add(text(l, "map_kind"));
    frontends.add(text(l, "frontend"));
    backends.add(text(l, "backend"));
  }

  // Table I: per (map kind, front-end): front-end success and total success per back-end.
  struct Rate {
    size_t ok = 0, n = 0;
  };
  std::map<std::pair<std::string, std::string>, Rate> front_rate;
  std::map<std::tuple<std::string, std::string, std::string>, Rate> total_rate;
  // Table II: per front-end; per back-end over successful trials.
  struct Perf {
    Mean total_ms, duration, jerk, tracking, energy, rpm3;
    size_t runs = 0;
  };
  std::map<std::string, Mean> front_ms;
  std::map<std::pair<std::string, std::string>, Perf> perf;
  std::map<std::tuple<std::string, std::string, std::string, std::string>, size_t> failures;

  for (const auto& l : lines) {
    const std::string kind = text(l, "map_kind"), fe = text(l, "frontend"), be = text(l, "backend");
    auto& fr = front_rate[{kind, fe}];
    fr.n++;
    fr.ok += flag(l, "frontend_success");
    auto& tr = total_rate[{kind, fe, be}];
    tr.n++;
    tr.ok += flag(l, "success");
    if (flag(l, "frontend_success")) front_ms[fe].add(l.value("frontend_ms", json(nullptr)));
    if (flag(l, "success")) {
      auto& p = perf[{fe, be}];
      p.runs++;
      p.total_ms.add(number_or_zero(l, "frontend_ms") + number_or_zero(l, "corridor_ms") +
                     number_or_zero(l, "backend_ms"));
      p.duration.add(l.value("duration_s", json(nullptr)));
      p.jerk.add(l.value("jerk_integral", json(nullptr)));
      p.tracking.add(l.value("tracking_error_m", json(nullptr)));
      p.energy.add(l.value("rotor_cubed_integral", json(nullptr)));
      p.rpm3.add(l.value("rpm3_mean", json(nullptr)));
    } else {
      std::string reason = text(l, "failure_reason");
      // Group by the reason's code ("infeasible: corridor violated" -> "infeasible").
      if (auto colon = reason.find(':'); colon != std::string::npos) reason.resize(colon);
      failures[{text(l, "failure_stage"), reason, fe, be}]++;
    }
  }

  json success = json::array();
  for (const auto& kind : kinds.names())
    for (const auto& fe : frontends.names()) {
      auto it = front_rate.find({kind, fe});
      if (it == front_rate.end()) continue;
      // Front-end success is the same on every back-end's line; count it per task.
      const size_t per_backend = std::max<size_t>(1, backends.names().size());
      json totals = json::object();
      for (const auto& be : backends.names()) {
        auto t = total_rate.find({kind, fe, be});
        totals[be] = t == total_rate.end() || t->second.n == 0
                         ? json(nullptr)
                         : json(double(t->second.ok) / double(t->second.n));
      }
      success.push_back({{"map_kind", kind},
                         {"frontend", fe},
                         {"runs", it->second.n / per_backend},
                         {"frontend_success", double(it->second.ok) / double(it->second.n)},
                         {"total_success", totals}});
    }

  json performance = json::array();
  for (const auto& fe : frontends.names()) {
    json per_backend = json::object();
    for (const auto& be : backends.names()) {
      auto it = perf.find({fe, be});
      if (it == perf.end()) {
        per_backend[be] = {{"runs", 0},
                           {"total_ms", nullptr},
                           {"duration_s", nullptr},
                           {"jerk_integral", nullptr},
                           {"tracking_error_m", nullptr},
                           {"rotor_cubed_integral", nullptr},
                           {"rpm3_mean", nullptr}};
        continue;
      }
      const Perf& p = it->second;
      per_backend[be] = {{"runs", p.runs},
                         {"total_ms", p.total_ms.value()},
                         {"duration_s", p.duration.value()},
                         {"jerk_integral", p.jerk.value()},
                         {"tracking_error_m", p.tracking.value()},
                         {"rotor_cubed_integral", p.energy.value()},
                         {"rpm3_mean", p.rpm3.value()}};
    }
    auto fm = front_ms.find(fe);
    performance.push_back(
        {{"frontend", fe},
         {"frontend_ms", fm == front_ms.end() ? json(nullptr) : fm->second.value()},
         {"backends", per_backend}});
  }

  json failure_rows = json::array();
  for (const auto& [key, count] : failures) {
    const auto& [stage, reason, fe, be] = key;
    failure_rows.push_back({{"stage", stage},
                            {"reason", reason},
                            {"frontend", fe},
                            {"backend", be},
                            {"count", count}});
  }
  std::stable_sort(failure_rows.begin(), failure_rows.end(),
                   [](const json& a, const json& b) { return a["count"] > b["count"]; });

  return {{"trials", lines.size()},
          {"map_kinds", kinds.names()},
          {"frontends", frontends.names()},
          {"backends", backends.names()},
          {"success", success},
          {"performance", performance},
          {"failures", failure_rows}};
}

namespace {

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

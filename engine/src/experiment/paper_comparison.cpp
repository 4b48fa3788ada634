#include "mpbench/experiment/paper_comparison.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "mpbench/experiment/paper_reference.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

const json* find_row(const json& rows, const std::string& kind, const std::string& frontend) {
  if (!rows.is_array()) return nullptr;
  for (const auto& r : rows)
    if (r.value("frontend", "") == frontend && (kind.empty() || r.value("map_kind", "") == kind))
      return &r;
  return nullptr;
}

RateComparison rate(const std::string& column, const json* rate_value, int64_t runs, double paper) {
  RateComparison c;
  c.column = column;
  c.paper = paper;
  if (!rate_value || !rate_value->is_number() || runs <= 0) return c;
  c.trials = runs;
  c.successes = std::llround(rate_value->get<double>() * static_cast<double>(runs));
  c.ours = static_cast<double>(c.successes) / static_cast<double>(runs);
  c.interval = wilson_interval(c.successes, c.trials);
  c.mark = c.interval.upper < paper   ? PaperMark::below
           : c.interval.lower > paper ? PaperMark::above
                                      : PaperMark::consistent;
  return c;
}

std::optional<double> number(const json& j, const char* key, double scale = 1) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>() * scale;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

const char* symbol(PaperMark m) {
  switch (m) {
    case PaperMark::below:
      return " ▼";
    case PaperMark::above:
      return " ▲";
    default:
      return "";
  }
}

std::string rate_cell(const RateComparison& c) {
  if (!c.ours) return "–";
  std::string ours = fmt("%.1f", 100 * *c.ours);
  if (c.mark == PaperMark::below || c.mark == PaperMark::above) ours = "**" + ours + "**";
  return ours + " [" + fmt("%.1f", 100 * c.interval.lower) + ", " +
         fmt("%.1f", 100 * c.interval.upper) + "]" + symbol(c.mark);
}

}  // namespace

const char* to_string(PaperMark mark) {
  switch (mark) {
    case PaperMark::below:
      return "below";
    case PaperMark::consistent:
      return "consistent";
    case PaperMark::above:
      return "above";
    default:
      return "no_data";
  }
}

PaperComparison compare_with_paper(const json& summary) {
  const PaperReference& ref = paper_reference();
  PaperComparison out;
  out.citation = ref.citation;
  const json empty = json::object();
  const json& success = summary.contains("success") ? summary["success"] : empty;
  for (const auto& p : ref.success) {
    SuccessComparisonRow row{p.map_kind, p.frontend, {}};
    const json* ours = find_row(success, p.map_kind, p.frontend);
    const int64_t runs = ours ? ours->value("runs", int64_t{0}) : 0;
    const json* totals =
        ours && ours->contains("total_success") ? &(*ours)["total_success"] : nullptr;
    auto total = [&](const char* be) -> const json* {
      return totals && totals->contains(be) ? &(*totals)[be] : nullptr;
    };
    row.cells.push_back(
        rate("frontend", ours ? &(*ours)["frontend_success"] : nullptr, runs, p.frontend_success));
    row.cells.push_back(rate("gcopter", total("gcopter"), runs, p.gcopter));
    row.cells.push_back(rate("altro", total("altro"), runs, p.altro));
    for (const auto& c : row.cells) {
      out.below += c.mark == PaperMark::below;
      out.consistent += c.mark == PaperMark::consistent;
      out.above += c.mark == PaperMark::above;
      out.no_data += c.mark == PaperMark::no_data;
    }
    out.success.push_back(std::move(row));
  }
  const json& performance = summary.contains("performance") ? summary["performance"] : empty;
  for (const auto& p : ref.performance) {
    PerformanceComparisonRow row{p.frontend, {}};
    const json* ours = find_row(performance, "", p.frontend);
    row.metrics.push_back(
        {"frontend_ms", "", ours ? number(*ours, "frontend_ms") : std::nullopt, p.frontend_ms, 0});
    for (const auto& [be, paper] :
         {std::pair<std::string, const PaperBackendPerformance*>{"gcopter", &p.gcopter},
          {"altro", &p.altro}}) {
      const json* b = ours && (*ours).contains("backends") && (*ours)["backends"].contains(be)
                          ? &(*ours)["backends"][be]
                          : nullptr;
      const json& bj = b ? *b : empty;
      const int64_t runs = b ? b->value("runs", int64_t{0}) : 0;
      row.metrics.push_back({"total_ms", be, number(bj, "total_ms"), paper->total_ms, runs});
      row.metrics.push_back({"duration_s", be, number(bj, "duration_s"), paper->duration_s, runs});
      row.metrics.push_back({"jerk", be, number(bj, "jerk_integral"), paper->jerk, runs});
      row.metrics.push_back(
          {"tracking_cm", be, number(bj, "tracking_error_m", 100), paper->tracking_cm, runs});
      row.metrics.push_back(
          {"rpm3_1e10", be, number(bj, "rotor_cubed_integral", 1e-10), paper->rpm3_1e10, runs});
    }
    out.performance.push_back(std::move(row));
  }
  return out;
}

json to_json(const PaperComparison& c) {
  json success = json::array();
  for (const auto& row : c.success) {
    json cells = json::array();
    for (const auto& cell : row.cells)
      cells.push_back({{"column", cell.column},
                       {"ours", cell.ours ? json(*cell.ours) : json(nullptr)},
                       {"successes", cell.successes},
                       {"trials", cell.trials},
                       {"lower", cell.ours ? json(cell.interval.lower) : json(nullptr)},
                       {"upper", cell.ours ? json(cell.interval.upper) : json(nullptr)},
                       {"paper", cell.paper},
                       {"mark", to_string(cell.mark)}});
    success.push_back({{"map_kind", row.map_kind}, {"frontend", row.frontend}, {"cells", cells}});
  }
  json performance = json::array();
  for (const auto& row : c.performance) {
    json metrics = json::array();
    for (const auto& m : row.metrics)
      metrics.push_back({{"metric", m.metric},
                         {"backend", m.backend},
                         {"ours", m.ours ? json(*m.ours) : json(nullptr)},
                         {"paper", m.paper},
                         {"runs", m.runs}});
    performance.push_back({{"frontend", row.frontend}, {"metrics", metrics}});
  }
  return {{"citation", c.citation},
          {"interval", "Wilson score, 95 %"},
          {"marks",
           {{"below", c.below},
            {"consistent", c.consistent},
            {"above", c.above},
            {"no_data", c.no_data}}},
          {"success", success},
          {"performance", performance}};
}

std::string to_markdown(const PaperComparison& c) {
  std::ostringstream os;
  os << "### Table I: success rate (%), ours [95 % Wilson interval] beside the paper\n\n"
     << "| map | front-end | front-end ours | paper | +GCOPTER ours | paper | +ALTRO ours | paper "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : c.success) {
    os << "| " << row.map_kind << " | " << row.frontend;
    for (const auto& cell : row.cells)
      os << " | " << rate_cell(cell) << " | " << fmt("%.1f", 100 * cell.paper);
    os << " |\n";
  }
  os << "\n▼ / ▲ (and bold): the whole 95 % interval lies below / above the paper's rate. "
     << "Cells: " << c.below << " below, " << c.consistent << " consistent, " << c.above
     << " above, " << c.no_data << " without data.\n\n";
  os << "### Table II: successful runs, ours / paper\n\n"
     << "| front-end | fe ms | back-end | runs | total ms | traj s | jerk² ∫‖j‖²dt "
        "| track cm (time mean) | RPM³ ∫Σω³dt ×1e10 |\n|---|---|---|---|---|---|---|---|---|\n";
  auto pair = [](const MetricComparison& m, const char* format) {
    return (m.ours ? fmt(format, *m.ours) : std::string("–")) + " / " + fmt(format, m.paper);
  };
  for (const auto& row : c.performance) {
    const MetricComparison& fe = row.metrics.front();
    for (size_t b = 0; b < 2; ++b) {
      const size_t at = 1 + 5 * b;
      os << "| " << (b == 0 ? row.frontend : "") << " | " << (b == 0 ? pair(fe, "%.0f") : "")
         << " | " << row.metrics[at].backend << " | " << row.metrics[at].runs << " | "
         << pair(row.metrics[at], "%.0f") << " | " << pair(row.metrics[at + 1], "%.2f") << " | "
         << pair(row.metrics[at + 2], "%.2f") << " | " << pair(row.metrics[at + 3], "%.1f") << " | "
         << pair(row.metrics[at + 4], "%.2f") << " |\n";
    }
  }
  os << "\nSource of the paper's numbers: " << c.citation << ".\n";
  return os.str();
}

}  // namespace mpb

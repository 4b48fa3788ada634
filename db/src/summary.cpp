#include "mpbench/db/summary.hpp"

#include <map>
#include <string>
#include <utility>

namespace mpb::db {

namespace {

// Parameters ?1..?4 in every query below.
constexpr const char* kWhere =
    " FROM trials WHERE experiment_id = ?1 AND (?2 = '' OR map_kind = ?2) "
    "AND (?3 = '' OR frontend = ?3) AND (?4 = '' OR backend = ?4) ";

Statement query(Connection& c, const std::string& sql, int64_t id, const TrialFilter& f) {
  Statement st(c, sql);
  st.bind(1, id).bind(2, f.map_kind).bind(3, f.frontend).bind(4, f.backend);
  return st;
}

nlohmann::json opt(const Statement& st, int col) {
  return st.is_null(col) ? nlohmann::json(nullptr) : nlohmann::json(st.real(col));
}

}  // namespace

nlohmann::json compute_summary(Connection& c, int64_t experiment_id, const TrialFilter& f) {
  nlohmann::json out = {{"experiment_id", experiment_id}};
  {
    auto st = query(c, std::string("SELECT COUNT(*)") + kWhere, experiment_id, f);
    st.step();
    out["trials"] = st.int64(0);
  }

  // Table I.
  nlohmann::json success = nlohmann::json::array();
  std::map<std::pair<std::string, std::string>, size_t> row_of;
  {
    auto st = query(c,
                    std::string("SELECT map_kind, frontend, AVG(COALESCE(frontend_success, 0)), "
                                "COUNT(DISTINCT map_uid || '#' || problem_index)") +
                        kWhere + "GROUP BY map_kind, frontend ORDER BY map_kind, frontend",
                    experiment_id, f);
    while (st.step()) {
      row_of[{st.text(0), st.text(1)}] = success.size();
      success.push_back({{"map_kind", st.text(0)},
                         {"frontend", st.text(1)},
                         {"frontend_success", st.real(2)},
                         {"runs", st.int64(3)},
                         {"total_success", nlohmann::json::object()}});
    }
  }
  {
    auto st = query(c,
                    std::string("SELECT map_kind, frontend, backend, AVG(COALESCE(success, 0))") +
                        kWhere + "GROUP BY map_kind, frontend, backend",
                    experiment_id, f);
    while (st.step())
      success[row_of.at({st.text(0), st.text(1)})]["total_success"][st.text(2)] = st.real(3);
  }
  out["success"] = std::move(success);

  // Table II.
  nlohmann::json performance = nlohmann::json::array();
  std::map<std::string, size_t> perf_of;
  {
    auto st = query(c,
                    std::string("SELECT frontend, AVG(CASE WHEN frontend_success = 1 THEN "
                                "frontend_ms END)") +
                        kWhere + "GROUP BY frontend ORDER BY frontend",
                    experiment_id, f);
    while (st.step()) {
      perf_of[st.text(0)] = performance.size();
      performance.push_back({{"frontend", st.text(0)},
                             {"frontend_ms", opt(st, 1)},
                             {"backends", nlohmann::json::object()}});
    }
  }
  {
    // Every (front-end, back-end) pair that ran, with its successful-trial means.
    auto st = query(c,
                    std::string("SELECT frontend, backend, "
                                "SUM(success = 1), "
                                "AVG(CASE WHEN success = 1 THEN COALESCE(frontend_ms, 0) + "
                                "COALESCE(corridor_ms, 0) + COALESCE(backend_ms, 0) END), "
                                "AVG(CASE WHEN success = 1 THEN duration_s END), "
                                "AVG(CASE WHEN success = 1 THEN jerk_integral END), "
                                "AVG(CASE WHEN success = 1 THEN tracking_error_m END), "
                                "AVG(CASE WHEN success = 1 THEN rpm3_mean END)") +
                        kWhere + "GROUP BY frontend, backend",
                    experiment_id, f);
    while (st.step()) {
      const bool any = !st.is_null(2) && st.int64(2) > 0;
      auto value = [&](int col) { return any ? opt(st, col) : nlohmann::json(nullptr); };
      performance[perf_of.at(st.text(0))]["backends"][st.text(1)] = {
          {"runs", st.is_null(2) ? 0 : st.int64(2)},
          {"total_ms", value(3)},
          {"duration_s", value(4)},
          {"jerk_integral", value(5)},
          {"tracking_error_m", value(6)},
          {"rpm3_mean", value(7)}};
    }
  }
  out["performance"] = std::move(performance);

  nlohmann::json failures = nlohmann::json::array();
  {
    auto st = query(c,
                    std::string("SELECT COALESCE(failure_stage, ''), COALESCE(failure_reason, ''), "
                                "frontend, backend, COUNT(*)") +
                        kWhere +
                        "AND COALESCE(success, 0) = 0 GROUP BY 1, 2, 3, 4 "
                        "ORDER BY COUNT(*) DESC, 1, 2, 3, 4",
                    experiment_id, f);
    while (st.step())
      failures.push_back({{"stage", st.text(0)},
                          {"reason", st.text(1)},
                          {"frontend", st.text(2)},
                          {"backend", st.text(3)},
                          {"count", st.int64(4)}});
  }
  out["failures"] = std::move(failures);
  return out;
}

nlohmann::json ecs_scatter(Connection& c, int64_t experiment_id) {
  const std::string pair = "t.frontend || '/' || t.backend";
  std::string sql = "SELECT m.id, m.kind, e.density, e.clutter, e.structure, COUNT(DISTINCT " +
                    pair + "), COUNT(DISTINCT CASE WHEN t.success = 1 THEN " + pair +
                    " END) FROM maps m JOIN ecs e ON e.map_id = m.id ";
  sql += experiment_id == 0 ? "LEFT JOIN trials t ON t.map_id = m.id "
                            : "JOIN trials t ON t.map_id = m.id AND t.experiment_id = ?1 ";
  sql += "GROUP BY m.id ORDER BY m.id";
  Statement st(c, sql);
  if (experiment_id != 0) st.bind(1, experiment_id);
  nlohmann::json maps = nlohmann::json::array();
  while (st.step())
    maps.push_back({{"id", st.int64(0)},
                    {"kind", st.text(1)},
                    {"density", st.real(2)},
                    {"clutter", st.real(3)},
                    {"structure", st.real(4)},
                    {"pairs_total", st.int64(5)},
                    {"pairs_succeeded", st.int64(6)}});
  return {{"maps", std::move(maps)}};
}

}  // namespace mpb::db

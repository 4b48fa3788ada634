#include "mpbench/db/summary.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "mpbench/db/experiments.hpp"
#include "mpbench/db/migrations.hpp"
#include "mpbench/db/trial_filter_sql.hpp"

namespace mpb::db {
namespace {

using json = nlohmann::json;

// The Table II metrics: the record's fields of role `mean` (real-valued).
std::vector<std::string> mean_fields() {
  std::vector<std::string> out;
  for (const auto& f : trial_fields())
    if (f.role == FieldRole::mean && std::holds_alternative<OptReal TrialRecord::*>(f.member))
      out.emplace_back(f.name);
  return out;
}

// One row per (map kind, front-end, back-end): everything Tables I and II need.
struct Group {
  std::string kind, frontend, backend;
  int64_t first_id = 0;  // the group's smallest trial id: first-appearance order
  int64_t trials = 0, frontend_ok = 0, ok = 0;
  double frontend_ms_sum = 0;
  int64_t frontend_ms_n = 0;
  double total_ms_sum = 0;
  std::vector<double> sums;
  std::vector<int64_t> counts;
};

std::vector<Group> groups(Connection& c, int64_t experiment_id, const TrialFilter& f,
                          const std::vector<std::string>& means) {
  // Compute time as in Table II: front-end + corridor + back-end of each successful trial.
  std::string sql =
      "SELECT map_kind, frontend, backend, MIN(id), COUNT(*), "
      "COUNT(CASE WHEN frontend_success = 1 THEN 1 END), COUNT(CASE WHEN success = 1 THEN 1 END), "
      "TOTAL(CASE WHEN frontend_success = 1 THEN frontend_ms END), "
      "COUNT(CASE WHEN frontend_success = 1 THEN frontend_ms END), "
      "TOTAL(CASE WHEN success = 1 THEN COALESCE(frontend_ms, 0) + COALESCE(corridor_ms, 0) + "
      "COALESCE(backend_ms, 0) END)";
  for (const auto& m : means)
    sql += ", TOTAL(CASE WHEN success = 1 THEN " + m + " END), COUNT(CASE WHEN success = 1 THEN " +
           m + " END)";
  sql += " FROM trials";
  sql += trial_filter_where(f);
  sql += " GROUP BY map_kind, frontend, backend";
  Statement st(c, sql);
  bind_trial_filter(st, experiment_id, f);
  std::vector<Group> out;
  while (st.step()) {
    Group g;
    g.kind = st.text(0);
    g.frontend = st.text(1);
    g.backend = st.text(2);
    g.first_id = st.int64(3);
    g.trials = st.int64(4);
    g.frontend_ok = st.int64(5);
    g.ok = st.int64(6);
    g.frontend_ms_sum = st.real(7);
    g.frontend_ms_n = st.int64(8);
    g.total_ms_sum = st.real(9);
    for (size_t k = 0; k < means.size(); ++k) {
      g.sums.push_back(st.real(10 + 2 * static_cast<int>(k)));
      g.counts.push_back(st.int64(11 + 2 * static_cast<int>(k)));
    }
    out.push_back(std::move(g));
  }
  return out;
}

json failures(Connection& c, int64_t experiment_id, const TrialFilter& f) {
  // Grouped by the reason's code: "infeasible: corridor violated" -> "infeasible".
  const std::string code =
      "CASE WHEN instr(failure_reason, ':') > 0 THEN substr(failure_reason, 1, "
      "instr(failure_reason, ':') - 1) ELSE failure_reason END";
  Statement st(c, "SELECT failure_stage, " + code +
                      " AS reason, frontend, backend, COUNT(*) AS n " + "FROM trials" +
                      trial_filter_where(f) + " AND success = 0 " +
                      "GROUP BY failure_stage, reason, frontend, backend " +
                      "ORDER BY n DESC, failure_stage, reason, frontend, backend");
  bind_trial_filter(st, experiment_id, f);
  json rows = json::array();
  while (st.step())
    rows.push_back({{"stage", st.text(0)},
                    {"reason", st.text(1)},
                    {"frontend", st.text(2)},
                    {"backend", st.text(3)},
                    {"count", st.int64(4)}});
  return rows;
}

// Names in order of first appearance, from the groups' first trial ids.
std::vector<std::string> ordered(const std::vector<Group>& gs, std::string Group::*name) {
  std::map<std::string, int64_t> first;
  for (const auto& g : gs) {
    auto [it, fresh] = first.emplace(g.*name, g.first_id);
    if (!fresh) it->second = std::min(it->second, g.first_id);
  }
  std::vector<std::pair<int64_t, std::string>> by_id;
  for (const auto& [n, id] : first) by_id.emplace_back(id, n);
  std::sort(by_id.begin(), by_id.end());
  std::vector<std::string> out;
  for (auto& [id, n] : by_id) out.push_back(std::move(n));
  return out;
}

json mean(double sum, int64_t n) {
  return n > 0 ? json(sum / static_cast<double>(n)) : json(nullptr);
}

}  // namespace

nlohmann::json experiment_summary(Connection& c, int64_t experiment_id, const TrialFilter& f) {
  const std::vector<std::string> means = mean_fields();
  const std::vector<Group> gs = groups(c, experiment_id, f, means);
  const auto kinds = ordered(gs, &Group::kind), frontends = ordered(gs, &Group::frontend),
             backends = ordered(gs, &Group::backend);
  auto find = [&](const std::string& k, const std::string& fe,
                  const std::string& be) -> const Group* {
    for (const auto& g : gs)
      if (g.kind == k && g.frontend == fe && g.backend == be) return &g;
    return nullptr;
  };
  int64_t trials = 0;
  for (const auto& g : gs) trials += g.trials;

  // Table I: per (map kind, front-end): front-end success (the same on every back-end's line,
  // so counted over the lines) and total success per back-end.
  json success = json::array();
  const int64_t per_backend = std::max<int64_t>(1, static_cast<int64_t>(backends.size()));
  for (const auto& kind : kinds)
    for (const auto& fe : frontends) {
      int64_t n = 0, fe_ok = 0;
      json totals = json::object();
      for (const auto& be : backends) {
        const Group* g = find(kind, fe, be);
        totals[be] = g && g->trials > 0 ? json(double(g->ok) / double(g->trials)) : json(nullptr);
        if (g) {
          n += g->trials;
          fe_ok += g->frontend_ok;
        }
      }
      if (n == 0) continue;
      success.push_back({{"map_kind", kind},
                         {"frontend", fe},
                         {"runs", n / per_backend},
                         {"frontend_success", double(fe_ok) / double(n)},
                         {"total_success", totals}});
    }

  // Table II: per front-end, then per back-end over the successful trials of every map kind.
  json performance = json::array();
  for (const auto& fe : frontends) {
    double fe_sum = 0;
    int64_t fe_n = 0;
    json per = json::object();
    for (const auto& be : backends) {
      int64_t runs = 0;
      double total = 0;
      std::vector<double> sums(means.size(), 0);
      std::vector<int64_t> counts(means.size(), 0);
      for (const auto& kind : kinds)
        if (const Group* g = find(kind, fe, be)) {
          fe_sum += g->frontend_ms_sum;
          fe_n += g->frontend_ms_n;
          runs += g->ok;
          total += g->total_ms_sum;
          for (size_t k = 0; k < means.size(); ++k) {
            sums[k] += g->sums[k];
            counts[k] += g->counts[k];
          }
        }
      json cell = {{"runs", runs}, {"total_ms", mean(total, runs)}};
      for (size_t k = 0; k < means.size(); ++k) cell[means[k]] = mean(sums[k], counts[k]);
      per[be] = cell;
    }
    performance.push_back(
        {{"frontend", fe}, {"frontend_ms", mean(fe_sum, fe_n)}, {"backends", per}});
  }

  return {{"trials", trials},
          {"map_kinds", kinds},
          {"frontends", frontends},
          {"backends", backends},
          {"success", success},
          {"performance", performance},
          {"failures", failures(c, experiment_id, f)}};
}

nlohmann::json summarize_records(const std::vector<TrialRecord>& records) {
  Connection c(":memory:");
  migrate(c);
  Transaction tx(c);
  ExperimentRow e;
  e.name = "summary";
  e.status = "done";
  insert_experiment(c, e);
  TrialInserter inserter(c);
  // Every line counts, even two with the same identity (files of separate runs): the identity
  // is made unique by the line's position.
  for (size_t i = 0; i < records.size(); ++i) {
    TrialRecord r = records[i];
    r.map_uid.append("#").append(std::to_string(i));
    inserter.insert(e.id, std::nullopt, std::nullopt, r);
  }
  tx.commit();
  return experiment_summary(c, e.id);
}

}  // namespace mpb::db

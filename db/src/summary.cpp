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

// Group of the row under `st` (columns 0-2: map kind, front-end, back-end): the last one when
// it is the same (rows of a group come together in the index's order), else found or added.
Group& group_of(Statement& st, std::vector<Group>& gs, size_t means) {
  const std::string_view kind = st.text_view(0), frontend = st.text_view(1),
                         backend = st.text_view(2);
  auto is = [&](const Group& g) {
    return g.backend == backend && g.frontend == frontend && g.kind == kind;
  };
  if (!gs.empty() && is(gs.back())) return gs.back();
  for (auto& g : gs)
    if (is(g)) return g;
  Group& g = gs.emplace_back();
  g.kind = kind;
  g.frontend = frontend;
  g.backend = backend;
  g.first_id = st.int64(3);
  g.sums.assign(means, 0);
  g.counts.assign(means, 0);
  return g;
}

std::vector<Group> groups(Connection& c, int64_t experiment_id, const TrialFilter& f,
                          const std::vector<std::string>& means) {
  // One pass over the covering index trials_summary, summed here. The same sums as a GROUP BY
  // with an aggregate per number (and in the same order, so to the bit), but SQLite spent about
  // 1.3 us per row calling ~30 aggregate functions; reading the columns costs a third of that.
  // Compute time as in Table II: front-end + corridor + back-end of each successful trial.
  std::string sql =
      "SELECT map_kind, frontend, backend, id, success, frontend_success, frontend_ms, "
      "corridor_ms, backend_ms";
  for (const auto& m : means) sql += ", " + m;
  sql += " FROM trials" + trial_filter_where(f);
  Statement st(c, sql);
  bind_trial_filter(st, experiment_id, f);
  std::vector<Group> out;
  constexpr int kFirstMean = 9;
  auto value = [&](int col) { return st.is_null(col) ? 0.0 : st.real(col); };
  while (st.step()) {
    Group& g = group_of(st, out, means.size());
    g.first_id = std::min(g.first_id, st.int64(3));
    ++g.trials;
    const bool ok = !st.is_null(4) && st.int64(4) == 1;
    if (!st.is_null(5) && st.int64(5) == 1) {
      ++g.frontend_ok;
      if (!st.is_null(6)) {
        g.frontend_ms_sum += st.real(6);
        ++g.frontend_ms_n;
      }
    }
    if (!ok) continue;
    ++g.ok;
    g.total_ms_sum += value(6) + value(7) + value(8);
    for (size_t k = 0; k < means.size(); ++k) {
      const int col = kFirstMean + static_cast<int>(k);
      if (st.is_null(col)) continue;
      g.sums[k] += st.real(col);
      ++g.counts[k];
    }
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

  // The counts each table is made of, per group in order of first appearance: what a trials
  // page's total for a filter on these columns sums (count_from_summary).
  std::vector<const Group*> by_first(gs.size());
  for (size_t i = 0; i < gs.size(); ++i) by_first[i] = &gs[i];
  std::sort(by_first.begin(), by_first.end(),
            [](const Group* a, const Group* b) { return a->first_id < b->first_id; });
  json group_rows = json::array();
  for (const Group* g : by_first)
    group_rows.push_back({{"map_kind", g->kind},
                          {"frontend", g->frontend},
                          {"backend", g->backend},
                          {"trials", g->trials},
                          {"successes", g->ok}});

  return {{"trials", trials},           {"groups", std::move(group_rows)},
          {"map_kinds", kinds},         {"frontends", frontends},
          {"backends", backends},       {"success", success},
          {"performance", performance}, {"failures", failures(c, experiment_id, f)}};
}

std::optional<int64_t> count_from_summary(const nlohmann::json& summary, const TrialFilter& of,
                                          const TrialFilter& f) {
  if (f.map_id || of.map_id) return std::nullopt;
  // Each of the summary's own terms must be one of f's, so its groups hold every trial f keeps.
  for (const auto& [mine, theirs] :
       {std::pair{&of.map_kind, &f.map_kind}, std::pair{&of.frontend, &f.frontend},
        std::pair{&of.backend, &f.backend}})
    if (!mine->empty() && *mine != *theirs) return std::nullopt;
  if (of.success && of.success != f.success) return std::nullopt;
  const auto groups = summary.find("groups");
  if (groups == summary.end() || !groups->is_array()) return std::nullopt;
  int64_t n = 0;
  for (const auto& g : *groups) {
    if ((!f.map_kind.empty() && g.at("map_kind") != f.map_kind) ||
        (!f.frontend.empty() && g.at("frontend") != f.frontend) ||
        (!f.backend.empty() && g.at("backend") != f.backend))
      continue;
    const int64_t trials = g.at("trials").get<int64_t>(), ok = g.at("successes").get<int64_t>();
    n += !f.success ? trials : *f.success ? ok : trials - ok;
  }
  return n;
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

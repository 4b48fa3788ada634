#include "mpbench/db/paired_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "mpbench/db/plot_metrics.hpp"

namespace mpb::db {

double paired_sample_key(const std::string& map_uid, int64_t problem_index) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the identity, then a SplitMix64 finaliser
  for (char ch : map_uid) h = (h ^ static_cast<uint8_t>(ch)) * 1099511628211ull;
  h ^= static_cast<uint64_t>(problem_index) + 0x9e3779b97f4a7c15ull;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) / 9007199254740992.0;  // 53 bits
}

namespace {

struct Attempt {
  int64_t id = 0;
  std::optional<int64_t> map_id;
  bool success = false;
  std::optional<double> value;
};

std::string problem_key(const std::string& uid, int64_t problem) {
  return uid + "#" + std::to_string(problem);
}

}  // namespace

nlohmann::json paired_comparison(Connection& c, int64_t experiment_id, const PairedQuery& q) {
  const PlotMetric* metric = find_plot_metric(q.metric);
  if (!metric) throw std::invalid_argument("unknown plot metric " + q.metric);
  // The map kinds listed first, so the search runs on the covering index trials_summary
  // (experiment_id, map_kind, frontend, backend, ..., map_id, problem_index, map_uid): the pair's
  // index entries only, never the table's rows nor the other pairs' entries. The kinds come from
  // a walk of that index's second column (one seek per kind; a DISTINCT would read every entry
  // of the experiment). `+id` keeps the planner from walking the (experiment_id, id) index
  // instead to save the sort.
  Statement st(c,
               "WITH RECURSIVE kinds(kind) AS (SELECT MIN(map_kind) FROM trials WHERE "
               "experiment_id = ?1 UNION ALL SELECT (SELECT MIN(map_kind) FROM trials WHERE "
               "experiment_id = ?1 AND map_kind > kinds.kind) FROM kinds WHERE kinds.kind IS NOT "
               "NULL) SELECT id, map_id, map_uid, problem_index, success, " +
                   metric->sql +
                   " FROM trials WHERE experiment_id = ?1 AND map_kind IN (SELECT kind FROM kinds "
                   "WHERE kind IS NOT NULL AND (?4 = '' OR kind = ?4)) AND frontend = ?2 AND "
                   "backend = ?3 ORDER BY +id");
  auto read = [&](const PlannerPair& p, auto&& each) {
    st.reset();
    st.bind(1, experiment_id).bind(2, p.frontend).bind(3, p.backend).bind(4, q.map_kind);
    while (st.step()) {
      Attempt a;
      a.id = st.int64(0);
      a.map_id = st.opt_int64(1);
      a.success = st.int64(4) != 0;
      a.value = st.opt_real(5);
      if (a.value && !std::isfinite(*a.value)) a.value.reset();
      each(st.text(2), st.int64(3), a);
    }
  };
  // Pair A's attempts by problem (the first trial of a problem if there are several).
  std::unordered_map<std::string, Attempt> of_a;
  read(q.a, [&](const std::string& uid, int64_t problem, const Attempt& a) {
    of_a.try_emplace(problem_key(uid, problem), a);
  });

  struct Matched {
    std::string uid;
    int64_t problem;
    Attempt a, b;
    const char* better;  // "a", "tie" or "b"
  };
  std::vector<Matched> compared;
  int64_t problems = 0, both = 0, a_only = 0, b_only = 0, neither = 0;
  int64_t a_better = 0, ties = 0, b_better = 0;
  read(q.b, [&](const std::string& uid, int64_t problem, const Attempt& b) {
    auto it = of_a.find(problem_key(uid, problem));
    if (it == of_a.end()) return;
    const Attempt a = it->second;
    of_a.erase(it);  // a problem counts once
    ++problems;
    if (a.success && b.success)
      ++both;
    else if (a.success)
      ++a_only;
    else if (b.success)
      ++b_only;
    else
      ++neither;
    if (!(a.success && b.success && a.value && b.value)) return;
    const double va = *a.value, vb = *b.value;
    const char* better = "tie";
    if (std::fabs(va - vb) <= q.tie * std::max(std::fabs(va), std::fabs(vb)))
      ++ties;
    else if (va < vb)
      ++a_better, better = "a";
    else
      ++b_better, better = "b";
    compared.push_back({uid, problem, a, b, better});
  });

  const auto n = static_cast<int64_t>(compared.size());
  const bool sampled = n > q.max_points;
  double cutoff = 1;  // keys below it are in the sample
  if (sampled) {
    std::vector<double> keys;
    keys.reserve(compared.size());
    for (const auto& m : compared) keys.push_back(paired_sample_key(m.uid, m.problem));
    std::nth_element(keys.begin(), keys.begin() + q.max_points, keys.end());
    cutoff = keys[static_cast<size_t>(q.max_points)];
  }
  nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array(),
                 maps = nlohmann::json::array(), a_ids = nlohmann::json::array(),
                 b_ids = nlohmann::json::array(), outcomes = nlohmann::json::array();
  for (const auto& m : compared) {
    if (sampled && !(paired_sample_key(m.uid, m.problem) < cutoff)) continue;
    xs.push_back(*m.a.value);
    ys.push_back(*m.b.value);
    maps.push_back(m.a.map_id ? nlohmann::json(*m.a.map_id) : nlohmann::json(nullptr));
    a_ids.push_back(m.a.id);
    b_ids.push_back(m.b.id);
    outcomes.push_back(m.better);
  }
  auto pair_json = [](const PlannerPair& p) {
    return nlohmann::json{{"frontend", p.frontend}, {"backend", p.backend}};
  };
  return {
      {"a", pair_json(q.a)},
      {"b", pair_json(q.b)},
      {"metric", metric->name},
      {"unit", metric->unit},
      {"metrics", plot_metrics_json()},
      {"map_kind", q.map_kind},
      {"tie", q.tie},
      {"problems", problems},
      {"success", {{"both", both}, {"a_only", a_only}, {"b_only", b_only}, {"neither", neither}}},
      {"compared", n},
      {"a_better", a_better},
      {"ties", ties},
      {"b_better", b_better},
      {"points",
       {{"sampled", sampled},
        {"a", std::move(xs)},
        {"b", std::move(ys)},
        {"map_id", std::move(maps)},
        {"a_trial", std::move(a_ids)},
        {"b_trial", std::move(b_ids)},
        {"outcome", std::move(outcomes)}}}};
}

}  // namespace mpb::db

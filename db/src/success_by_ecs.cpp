#include "mpbench/db/success_by_ecs.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <unordered_map>

#include "mpbench/db/distributions.hpp"
#include "mpbench/db/trial_filter_sql.hpp"

namespace mpb::db {

std::vector<double> quantile_edges(std::vector<double> values, int bins) {
  std::vector<double> edges;
  if (values.empty() || bins < 1) return edges;
  std::sort(values.begin(), values.end());
  for (int j = 0; j <= bins; ++j) {
    const double e = quantile_sorted(values, static_cast<double>(j) / bins);
    if (edges.empty() || e > edges.back()) edges.push_back(e);
  }
  if (edges.size() == 1) edges.push_back(edges[0]);  // every map has the same value
  return edges;
}

size_t ecs_bin(const std::vector<double>& edges, double v) {
  const size_t bins = edges.size() - 1;
  const auto it = std::upper_bound(edges.begin(), edges.end(), v);
  const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, it - edges.begin() - 1));
  return std::min(i, bins - 1);
}

namespace {

constexpr const char* kComponents[] = {"density", "clutter", "structure"};

struct Counts {
  int64_t n = 0, k = 0;
};

// One map's outcomes: per pair and per front-end, in the experiment-wide index order.
struct MapOutcomes {
  size_t kind = 0;
  std::array<double, 3> ecs{};
  std::vector<Counts> pairs, frontends;
};

// Names in order of first appearance -> index.
struct Names {
  std::vector<std::string> list;
  std::map<std::string, size_t> index;
  size_t of(const std::string& name) {
    auto [it, fresh] = index.emplace(name, list.size());
    if (fresh) list.push_back(name);
    return it->second;
  }
};

template <typename T>
T& at(std::vector<T>& v, size_t i) {
  if (v.size() <= i) v.resize(i + 1);
  return v[i];
}

}  // namespace

nlohmann::json success_by_ecs(Connection& c, int64_t experiment_id, const TrialFilter& f,
                              int bins) {
  Statement st(c,
               "SELECT map_uid, map_kind, frontend, backend, ecs_density, ecs_clutter, "
               "ecs_structure, success, frontend_success FROM trials" +
                   trial_filter_where(f) + " ORDER BY id");
  bind_trial_filter(st, experiment_id, f);

  Names kinds, frontends, pairs;
  std::vector<std::string> pair_frontend, pair_backend;
  // The back-end whose lines count a front-end's tasks: the first one seen with it. Each task
  // (map, problem, front-end) has one line per back-end, all written together.
  std::map<std::string, std::string> task_backend;
  std::unordered_map<std::string, MapOutcomes> maps;
  std::vector<std::string> map_order;
  int64_t without_ecs = 0;
  while (st.step()) {
    if (st.is_null(4) || st.is_null(5) || st.is_null(6)) {
      ++without_ecs;
      continue;
    }
    const std::string uid = st.text(0), fe = st.text(2), be = st.text(3);
    auto [it, fresh] = maps.try_emplace(uid);
    MapOutcomes& m = it->second;
    if (fresh) {
      m.kind = kinds.of(st.text(1));
      m.ecs = {st.real(4), st.real(5), st.real(6)};
      map_order.push_back(uid);
    }
    const size_t p = pairs.of(fe + "\n" + be);
    if (p == pair_frontend.size()) {
      pair_frontend.push_back(fe);
      pair_backend.push_back(be);
    }
    const bool ok = st.int64(7) != 0;
    Counts& pc = at(m.pairs, p);
    ++pc.n;
    pc.k += ok ? 1 : 0;
    const size_t fi = frontends.of(fe);
    if (task_backend.emplace(fe, be).first->second == be) {
      Counts& fc = at(m.frontends, fi);
      ++fc.n;
      fc.k += !st.is_null(8) && st.int64(8) != 0 ? 1 : 0;
    }
  }

  nlohmann::json kinds_json = nlohmann::json::array();
  for (size_t kind = 0; kind < kinds.list.size(); ++kind) {
    std::vector<const MapOutcomes*> of_kind;
    for (const auto& uid : map_order)
      if (const MapOutcomes& m = maps.at(uid); m.kind == kind) of_kind.push_back(&m);
    nlohmann::json components = nlohmann::json::object();
    for (size_t comp = 0; comp < 3; ++comp) {
      std::vector<double> values;
      for (const auto* m : of_kind) values.push_back(m->ecs[comp]);
      const std::vector<double> edges = quantile_edges(values, bins);
      const size_t nb = edges.size() - 1;
      std::vector<int64_t> bin_maps(nb, 0);
      std::vector<double> x(nb, 0);
      std::vector<std::vector<Counts>> per_pair(pairs.list.size(), std::vector<Counts>(nb)),
          per_fe(frontends.list.size(), std::vector<Counts>(nb));
      for (const auto* m : of_kind) {
        const size_t b = ecs_bin(edges, m->ecs[comp]);
        ++bin_maps[b];
        x[b] += m->ecs[comp];
        for (size_t p = 0; p < m->pairs.size(); ++p) {
          per_pair[p][b].n += m->pairs[p].n;
          per_pair[p][b].k += m->pairs[p].k;
        }
        for (size_t fi = 0; fi < m->frontends.size(); ++fi) {
          per_fe[fi][b].n += m->frontends[fi].n;
          per_fe[fi][b].k += m->frontends[fi].k;
        }
      }
      for (size_t b = 0; b < nb; ++b)
        if (bin_maps[b]) x[b] /= static_cast<double>(bin_maps[b]);
      auto series = [&](const std::vector<Counts>& counts, const char* n_name) {
        nlohmann::json n = nlohmann::json::array(), k = nlohmann::json::array();
        for (const auto& cnt : counts) {
          n.push_back(cnt.n);
          k.push_back(cnt.k);
        }
        return nlohmann::json{{n_name, n}, {"successes", k}};
      };
      nlohmann::json pair_rows = nlohmann::json::array(), fe_rows = nlohmann::json::array();
      for (size_t p = 0; p < pairs.list.size(); ++p) {
        int64_t total = 0;
        for (const auto& cnt : per_pair[p]) total += cnt.n;
        if (total == 0) continue;  // the pair never flew a map of this kind
        auto row = series(per_pair[p], "trials");
        row["frontend"] = pair_frontend[p];
        row["backend"] = pair_backend[p];
        pair_rows.push_back(std::move(row));
      }
      for (size_t fi = 0; fi < frontends.list.size(); ++fi) {
        int64_t total = 0;
        for (const auto& cnt : per_fe[fi]) total += cnt.n;
        if (total == 0) continue;
        auto row = series(per_fe[fi], "tasks");
        row["frontend"] = frontends.list[fi];
        fe_rows.push_back(std::move(row));
      }
      components[kComponents[comp]] = {{"edges", edges},
                                       {"maps", bin_maps},
                                       {"x", x},
                                       {"pairs", std::move(pair_rows)},
                                       {"frontends", std::move(fe_rows)}};
    }
    kinds_json.push_back({{"map_kind", kinds.list[kind]},
                          {"maps", static_cast<int64_t>(of_kind.size())},
                          {"components", std::move(components)}});
  }
  return {{"bins", bins},
          {"components", {"density", "clutter", "structure"}},
          {"kinds", std::move(kinds_json)},
          {"without_ecs", without_ecs}};
}

}  // namespace mpb::db

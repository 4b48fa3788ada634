#pragma once
// The reference summary: Tables I and II and the failure table computed the obvious way, one
// record at a time in C++, straight from the definitions in docs/experiments.md. The SQL
// aggregates (db/summary.hpp) must give the same numbers; this is the only other
// implementation, and it lives here, in the tests.
#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/experiment/trial_record.hpp"

namespace mpb::testing_support {

inline nlohmann::json reference_summary(const std::vector<TrialRecord>& records) {
  using json = nlohmann::json;
  auto first_seen = [&](auto name_of) {
    std::vector<std::string> out;
    for (const auto& r : records)
      if (std::find(out.begin(), out.end(), name_of(r)) == out.end()) out.push_back(name_of(r));
    return out;
  };
  const auto kinds = first_seen([](const TrialRecord& r) { return r.map_kind; });
  const auto frontends = first_seen([](const TrialRecord& r) { return r.frontend; });
  const auto backends = first_seen([](const TrialRecord& r) { return r.backend; });
  std::vector<const TrialField*> means;
  for (const auto& f : trial_fields())
    if (f.role == FieldRole::mean) means.push_back(&f);
  auto metric = [](const TrialRecord& r, const TrialField& f) {
    return r.*std::get<OptReal TrialRecord::*>(f.member);
  };
  auto mean = [](const std::vector<double>& v) {
    if (v.empty()) return json(nullptr);
    double s = 0;
    for (double x : v) s += x;
    return json(s / static_cast<double>(v.size()));
  };

  json success = json::array();
  for (const auto& kind : kinds)
    for (const auto& fe : frontends) {
      size_t n = 0, fe_ok = 0;
      json totals = json::object();
      for (const auto& be : backends) {
        size_t pair_n = 0, ok = 0;
        for (const auto& r : records)
          if (r.map_kind == kind && r.frontend == fe && r.backend == be) {
            ++pair_n;
            ok += r.success;
            fe_ok += r.frontend_success == true;
          }
        n += pair_n;
        totals[be] = pair_n ? json(double(ok) / double(pair_n)) : json(nullptr);
      }
      if (n == 0) continue;
      success.push_back({{"map_kind", kind},
                         {"frontend", fe},
                         {"runs", n / std::max<size_t>(1, backends.size())},
                         {"frontend_success", double(fe_ok) / double(n)},
                         {"total_success", totals}});
    }

  json performance = json::array();
  for (const auto& fe : frontends) {
    std::vector<double> fe_ms;
    json per = json::object();
    for (const auto& be : backends) {
      std::vector<double> total;
      std::vector<std::vector<double>> values(means.size());
      for (const auto& r : records) {
        if (r.frontend != fe || r.backend != be) continue;
        if (r.frontend_success == true && r.frontend_ms) fe_ms.push_back(*r.frontend_ms);
        if (!r.success) continue;
        total.push_back(r.frontend_ms.value_or(0) + r.corridor_ms.value_or(0) +
                        r.backend_ms.value_or(0));
        for (size_t k = 0; k < means.size(); ++k)
          if (auto v = metric(r, *means[k])) values[k].push_back(*v);
      }
      json cell = {{"runs", total.size()}, {"total_ms", mean(total)}};
      for (size_t k = 0; k < means.size(); ++k) cell[std::string(means[k]->name)] = mean(values[k]);
      per[be] = cell;
    }
    performance.push_back({{"frontend", fe}, {"frontend_ms", mean(fe_ms)}, {"backends", per}});
  }

  std::map<std::tuple<std::string, std::string, std::string, std::string>, size_t> failures;
  for (const auto& r : records) {
    if (r.success) continue;
    std::string reason = r.failure_reason;
    if (auto colon = reason.find(':'); colon != std::string::npos) reason.resize(colon);
    failures[{r.failure_stage, reason, r.frontend, r.backend}]++;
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

  // Trials and successes per (map kind, front-end, back-end), in order of first appearance.
  json groups = json::array();
  std::vector<std::tuple<std::string, std::string, std::string>> seen;
  for (const auto& r : records) {
    const auto key = std::make_tuple(r.map_kind, r.frontend, r.backend);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    size_t n = 0, ok = 0;
    for (const auto& o : records)
      if (std::make_tuple(o.map_kind, o.frontend, o.backend) == key) {
        ++n;
        ok += o.success;
      }
    groups.push_back({{"map_kind", r.map_kind},
                      {"frontend", r.frontend},
                      {"backend", r.backend},
                      {"trials", n},
                      {"successes", ok}});
  }

  return {{"trials", records.size()}, {"map_kinds", kinds}, {"frontends", frontends},
          {"backends", backends},     {"success", success}, {"performance", performance},
          {"failures", failure_rows}, {"groups", groups}};
}

}  // namespace mpb::testing_support

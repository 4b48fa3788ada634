// The plots' aggregates (distributions, success by ECS bin, paired comparisons) on a real
// SQLite file: hand-computed cases first, then a reference computed straight from the records.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/distributions.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/paired_comparison.hpp"
#include "mpbench/db/plot_metrics.hpp"
#include "mpbench/db/success_by_ecs.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {
namespace {

using nlohmann::json;
using testing_support::TempDir;

// One metric's distribution over the fixture's experiment.
template <typename Fx>
json distribution(Fx& fx, const std::string& metric, const TrialFilter& f = {}) {
  return fx.read([&](Connection& c) {
    return metric_distribution(c, fx.experiment, f, *find_plot_metric(metric));
  });
}

std::vector<double> values_of(const json& sketch) {
  return sketch["values"].get<std::vector<double>>();
}

// "m<i>" (appended, not `"m" + std::to_string(i)`, which GCC 12 warns about with -Wrestrict).
std::string map_name(int i) {
  std::string s = "m";
  s += std::to_string(i);
  return s;
}

TEST(QuantileSorted, Type7InterpolatesBetweenOrderStatistics) {
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0), 1);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 1), 4);
  EXPECT_DOUBLE_EQ(quantile_sorted({7}, 0.3), 7);
}

TEST(QuantileSketch, SmallSamplesAreKeptWholeAndSorted) {
  const auto s = sketch_of({3, 1, 2});
  EXPECT_TRUE(s.exact);
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 2);
  EXPECT_EQ(s.values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(sketch_of({}).n, 0);
}

TEST(QuantileSketch, LargeSamplesKeepQuantilesIncludingTheQuartiles) {
  std::vector<double> v;
  for (int i = 1000; i >= 0; --i) v.push_back(i);  // 0..1000, reversed
  const auto s = sketch_of(v, 201);
  EXPECT_FALSE(s.exact);
  EXPECT_EQ(s.n, 1001);
  EXPECT_DOUBLE_EQ(s.mean, 500);
  ASSERT_EQ(s.values.size(), 201u);
  for (size_t i = 0; i < 201; ++i) EXPECT_DOUBLE_EQ(s.values[i], 5.0 * i);  // p_i = i / 200
  // The quartiles of the sample are points of the sketch.
  std::sort(v.begin(), v.end());
  EXPECT_DOUBLE_EQ(s.values[50], quantile_sorted(v, 0.25));
  EXPECT_DOUBLE_EQ(s.values[100], quantile_sorted(v, 0.5));
  EXPECT_DOUBLE_EQ(s.values[150], quantile_sorted(v, 0.75));
}

TEST(EcsBins, EdgesAtQuantilesMergedWhenEqual) {
  EXPECT_EQ(quantile_edges({8, 1, 2, 3, 4, 5, 6, 7}, 4),
            (std::vector<double>{1, 2.75, 4.5, 6.25, 8}));
  EXPECT_EQ(quantile_edges({1, 1, 1, 2}, 2), (std::vector<double>{1, 2}));  // median is 1
  EXPECT_EQ(quantile_edges({0.3, 0.3}, 5), (std::vector<double>{0.3, 0.3}));
  EXPECT_TRUE(quantile_edges({}, 5).empty());
  const std::vector<double> e = {1, 2, 3};
  EXPECT_EQ(ecs_bin(e, 1), 0u);
  EXPECT_EQ(ecs_bin(e, 1.99), 0u);
  EXPECT_EQ(ecs_bin(e, 2), 1u);
  EXPECT_EQ(ecs_bin(e, 3), 1u);  // the last bin is closed
  EXPECT_EQ(ecs_bin({0.3, 0.3}, 0.3), 0u);
}

TEST(PlotMetrics, TotalTimeThenTimingThenTableTwoFields) {
  const auto& m = plot_metrics();
  ASSERT_GE(m.size(), 7u);
  EXPECT_EQ(m[0].name, "total_ms");
  for (const char* name : {"frontend_ms", "backend_ms", "duration_s", "jerk_integral",
                           "tracking_error_m", "rpm3_mean"})
    EXPECT_NE(find_plot_metric(name), nullptr) << name;
  EXPECT_EQ(find_plot_metric("seed"), nullptr);
  EXPECT_EQ(find_plot_metric("frontend_ms")->unit, "ms");
}

// A database with one experiment; trials added through the real inserter.
struct PlotFixture {
  TempDir dir;
  Database db{dir.file("plots.db")};
  int64_t experiment = 0;
  int64_t next_task = 0;
  PlotFixture() {
    ExperimentRow e;
    e.name = "plots";
    experiment = db.write([&](Connection& c) { return insert_experiment(c, e); });
  }
  int64_t add(const TrialRecord& r) {
    return *db.write(
        [&](Connection& c) { return insert_trial(c, experiment, std::nullopt, std::nullopt, r); });
  }
  template <typename F>
  auto read(F&& f) {
    return db.read([&](Connection& c) { return f(c); });
  }
};

TrialRecord trial(const std::string& map, int problem, const std::string& fe, const std::string& be,
                  bool ok, double fe_ms = 1, double be_ms = 10) {
  TrialRecord r;
  r.experiment = "plots";
  r.map_uid = map;
  r.map_kind = "maze";
  r.ecs = EcsValue{0.1, 0.2, 0.5};
  r.problem_index = problem;
  r.frontend = fe;
  r.backend = be;
  r.seed = 7;
  r.frontend_success = true;
  r.frontend_ms = fe_ms;
  r.corridor_ms = 0.5;
  r.backend_ms = be_ms;
  r.backend_success = ok;
  r.success = ok;
  r.failure_stage = ok ? "" : "backend";
  if (ok) r.duration_s = 4;
  return r;
}

TEST(MetricDistributions, GroupsPerPairWithSuccessesAndFailuresApart) {
  PlotFixture fx;
  fx.add(trial("m1", 0, "jps", "gcopter", true, 1, 10));  // total 11.5
  fx.add(trial("m1", 0, "jps", "altro", false, 1, 30));   // failed, total 31.5
  fx.add(trial("m2", 0, "jps", "gcopter", true, 3, 20));  // total 23.5
  TrialRecord no_stage = trial("m3", 0, "jps", "gcopter", false);
  no_stage.frontend_ms.reset();
  no_stage.corridor_ms.reset();
  no_stage.backend_ms.reset();
  no_stage.failure_stage = "problem";
  fx.add(no_stage);
  const json total = distribution(fx, "total_ms");
  EXPECT_EQ(total["unit"], "ms");
  EXPECT_EQ(total["metrics"].size(), plot_metrics().size());
  EXPECT_EQ(total["metrics"][0]["name"], "total_ms");
  ASSERT_EQ(total["groups"].size(), 2u);
  const json& g = total["groups"][0];  // first seen
  EXPECT_EQ(g["frontend"], "jps");
  EXPECT_EQ(g["backend"], "gcopter");
  EXPECT_EQ(g["trials"], 3);
  EXPECT_EQ(g["successes"], 2);
  EXPECT_EQ(values_of(g["ok"]), (std::vector<double>{11.5, 23.5}));
  EXPECT_DOUBLE_EQ(g["ok"]["mean"].get<double>(), 17.5);
  EXPECT_EQ(g["failed"]["n"], 0);  // the trial where no stage ran has no time
  EXPECT_TRUE(g["failed"]["mean"].is_null());
  EXPECT_EQ(values_of(total["groups"][1]["failed"]), (std::vector<double>{31.5}));
  EXPECT_EQ(distribution(fx, "duration_s")["groups"][1]["ok"]["n"], 0);
  EXPECT_EQ(values_of(distribution(fx, "backend_ms")["groups"][0]["ok"]),
            (std::vector<double>{10, 20}));
  // Filters narrow the trials.
  TrialFilter f;
  f.backend = "altro";
  const json only = distribution(fx, "total_ms", f);
  ASSERT_EQ(only["groups"].size(), 1u);
  EXPECT_EQ(only["groups"][0]["backend"], "altro");
}

TEST(MetricDistributions, EqualsAReferenceOnSeededRandomTrials) {
  PlotFixture fx;
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> ms(2.0, 1.5);  // spans decades
  std::bernoulli_distribution ok(0.7);
  std::map<std::string, std::vector<double>> reference;  // pair -> successful back-end ms
  const std::vector<std::string> fes = {"jps", "rrtstar"};
  for (int i = 0; i < 700; ++i) {
    const std::string fe = fes[i % 2];
    TrialRecord r = trial(map_name(i), 0, fe, "gcopter", ok(rng), ms(rng), ms(rng));
    if (r.success) reference[fe].push_back(*r.backend_ms);
    fx.add(r);
  }
  const json d = distribution(fx, "backend_ms");  // not a temporary: the loop reads its groups
  for (const auto& g : d["groups"]) {
    auto ref = reference[g["frontend"].get<std::string>()];
    std::sort(ref.begin(), ref.end());
    ASSERT_GT(ref.size(), kSketchSize);  // a sketch, not the whole sample
    EXPECT_FALSE(g["ok"]["exact"].get<bool>());
    EXPECT_EQ(g["ok"]["n"].get<size_t>(), ref.size());
    const auto v = values_of(g["ok"]);
    ASSERT_EQ(v.size(), kSketchSize);
    for (size_t i = 0; i < kSketchSize; ++i)
      EXPECT_DOUBLE_EQ(v[i], quantile_sorted(ref, i / double(kSketchSize - 1)));
    EXPECT_EQ(v.front(), ref.front());
    EXPECT_EQ(v.back(), ref.back());
  }
}

TEST(SuccessByEcs, CountsPerBinPairAndFrontEndTask) {
  PlotFixture fx;
  // Four maze maps with clutter 0.1 .. 0.4; two bins: {0.1, 0.2} and {0.3, 0.4}.
  for (int m = 0; m < 4; ++m) {
    const std::string uid = map_name(m);
    for (const char* be : {"gcopter", "altro"}) {
      // jps succeeds on the low-clutter maps only; both back-ends share the front-end's result.
      TrialRecord r = trial(uid, 0, "jps", be, m < 2);
      r.ecs = EcsValue{0.05 * (m + 1), 0.1 * (m + 1), 0.5};
      r.frontend_success = m < 3;
      fx.add(r);
    }
  }
  TrialRecord unknown = trial("no-ecs", 0, "jps", "gcopter", false);
  unknown.ecs.reset();
  fx.add(unknown);
  const json s = fx.read([&](Connection& c) { return success_by_ecs(c, fx.experiment, {}, 2); });
  EXPECT_EQ(s["without_ecs"], 1);
  ASSERT_EQ(s["kinds"].size(), 1u);
  const json& kind = s["kinds"][0];
  EXPECT_EQ(kind["map_kind"], "maze");
  EXPECT_EQ(kind["maps"], 4);
  const json& clutter = kind["components"]["clutter"];
  const auto edges = clutter["edges"].get<std::vector<double>>();
  ASSERT_EQ(edges.size(), 3u);
  EXPECT_NEAR(edges[1], 0.25, 1e-12);
  EXPECT_EQ(clutter["maps"], json({2, 2}));
  EXPECT_NEAR(clutter["x"][0].get<double>(), 0.15, 1e-12);
  ASSERT_EQ(clutter["pairs"].size(), 2u);
  EXPECT_EQ(clutter["pairs"][0]["backend"], "gcopter");
  EXPECT_EQ(clutter["pairs"][0]["trials"], json({2, 2}));
  EXPECT_EQ(clutter["pairs"][0]["successes"], json({2, 0}));
  // The front-end alone: one task per map (not one per back-end), 3 of 4 found a path.
  ASSERT_EQ(clutter["frontends"].size(), 1u);
  EXPECT_EQ(clutter["frontends"][0]["tasks"], json({2, 2}));
  EXPECT_EQ(clutter["frontends"][0]["successes"], json({2, 1}));
  // Structure is the same on every map: one bin holding everything.
  const json& structure = kind["components"]["structure"];
  EXPECT_EQ(structure["edges"], json({0.5, 0.5}));
  EXPECT_EQ(structure["pairs"][1]["trials"], json({4}));
}

TEST(SuccessByEcs, BinsAddUpToEveryPairsTrials) {
  PlotFixture fx;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::map<std::string, std::pair<int64_t, int64_t>> totals;  // pair -> (trials, successes)
  for (int m = 0; m < 60; ++m) {
    const EcsValue ecs{u(rng) * 0.3, u(rng) * 0.5, u(rng)};
    for (const char* fe : {"jps", "mpl"})
      for (const char* be : {"gcopter", "altro"}) {
        TrialRecord r = trial(map_name(m), 0, fe, be, u(rng) < ecs.clutter * 2);
        r.ecs = ecs;
        r.map_kind = m % 3 ? "maze" : "obstacle";
        fx.add(r);
        auto& t = totals[std::string(fe) + "/" + be];
        ++t.first;
        t.second += r.success;
      }
  }
  const json s = fx.read([&](Connection& c) { return success_by_ecs(c, fx.experiment, {}, 5); });
  for (const char* comp : {"density", "clutter", "structure"}) {
    std::map<std::string, std::pair<int64_t, int64_t>> got;
    int64_t maps = 0;
    for (const auto& kind : s["kinds"]) {
      const json& cdata = kind["components"][comp];
      for (const auto& n : cdata["maps"]) maps += n.get<int64_t>();
      for (const auto& p : cdata["pairs"]) {
        auto& t = got[p["frontend"].get<std::string>() + "/" + p["backend"].get<std::string>()];
        for (size_t b = 0; b < p["trials"].size(); ++b) {
          t.first += p["trials"][b].get<int64_t>();
          t.second += p["successes"][b].get<int64_t>();
        }
      }
    }
    EXPECT_EQ(maps, 60) << comp;
    EXPECT_EQ(got, totals) << comp;
  }
}

TEST(PairedComparison, SuccessTableWinsTiesAndLossesOnCommonProblems) {
  PlotFixture fx;
  // Problems 0..5 on one map, both pairs attempt 0..4; B alone attempts 5.
  //   p0: both succeed, A faster (10 vs 20)      -> A better
  //   p1: both succeed, 100 vs 100.5 (within 1 %) -> tie
  //   p2: both succeed, B faster                   -> B better
  //   p3: only A succeeds; p4: neither
  const double a_ms[] = {10, 100, 50, 5, 5}, b_ms[] = {20, 100.5, 30, 5, 5};
  const bool a_ok[] = {true, true, true, true, false}, b_ok[] = {true, true, true, false, false};
  for (int p = 0; p < 5; ++p) {
    fx.add(trial("m", p, "jps", "gcopter", a_ok[p], 0, a_ms[p]));
    fx.add(trial("m", p, "rrtstar", "gcopter", b_ok[p], 0, b_ms[p]));
  }
  fx.add(trial("m", 5, "rrtstar", "gcopter", true));
  PairedQuery q;
  q.a = {"jps", "gcopter"};
  q.b = {"rrtstar", "gcopter"};
  q.metric = "backend_ms";
  const json r = fx.read([&](Connection& c) { return paired_comparison(c, fx.experiment, q); });
  EXPECT_EQ(r["problems"], 5);
  EXPECT_EQ(r["success"], json({{"both", 3}, {"a_only", 1}, {"b_only", 0}, {"neither", 1}}));
  EXPECT_EQ(r["compared"], 3);
  EXPECT_EQ(r["a_better"], 1);
  EXPECT_EQ(r["ties"], 1);
  EXPECT_EQ(r["b_better"], 1);
  EXPECT_EQ(r["points"]["a"], json({10.0, 100.0, 50.0}));
  EXPECT_EQ(r["points"]["b"], json({20.0, 100.5, 30.0}));
  EXPECT_EQ(r["points"]["outcome"], json({"a", "tie", "b"}));
  EXPECT_FALSE(r["points"]["sampled"].get<bool>());
  q.tie = 0;  // exact ties only
  const json strict =
      fx.read([&](Connection& c) { return paired_comparison(c, fx.experiment, q); });
  EXPECT_EQ(strict["a_better"], 2);
  EXPECT_EQ(strict["ties"], 0);
}

TEST(PairedComparison, ScatterSampleHasExactlyMaxPointsAndKeepsItsProblems) {
  PlotFixture fx;
  for (int p = 0; p < 300; ++p) {
    fx.add(trial("m", p, "jps", "gcopter", true, 0, p));
    fx.add(trial("m", p, "mpl", "gcopter", true, 0, 2 * p + 1));
  }
  PairedQuery q;
  q.a = {"jps", "gcopter"};
  q.b = {"mpl", "gcopter"};
  q.metric = "backend_ms";
  q.max_points = 50;
  const json r = fx.read([&](Connection& c) { return paired_comparison(c, fx.experiment, q); });
  EXPECT_EQ(r["compared"], 300);
  EXPECT_EQ(r["a_better"], 300);  // counts are over every problem, not the sample
  EXPECT_TRUE(r["points"]["sampled"].get<bool>());
  ASSERT_EQ(r["points"]["a"].size(), 50u);
  // The sample is the 50 problems with the smallest keys: deterministic, and a point shown now
  // is shown again while the other problems' keys stay above it.
  std::vector<std::pair<double, int>> keys;
  for (int p = 0; p < 300; ++p) keys.push_back({paired_sample_key("m", p), p});
  std::sort(keys.begin(), keys.end());
  std::set<double> expected;
  for (int i = 0; i < 50; ++i) expected.insert(keys[i].second);  // a's value is p
  std::set<double> got;
  for (const auto& v : r["points"]["a"]) got.insert(v.get<double>());
  EXPECT_EQ(got, expected);
  EXPECT_NE(paired_sample_key("m", 1), paired_sample_key("m", 2));
}

}  // namespace
}  // namespace mpb::db

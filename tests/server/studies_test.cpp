// Tuning studies through the real server (docs/tuning.md): POST /api/studies is validated whole
// (422 naming the key), and a seeded study on two small maps with iteration budgets is
// reproducible (same parameters, same values) and improves a deliberately bad start (RRT* range
// 0.1 m, its declared minimum). The study's child is the real scripts/tune.py (Debian's
// python3-optuna).
#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::body_json;
using testing_support::ServerProcess;
using testing_support::TempDir;

// Two small open mazes; RRT* with an iteration budget, so every trial is deterministic. With 200
// iterations a 0.1 m range solves neither, 0.5 m and more solve both.
json judged_spec(uint64_t seed) {
  return {{"seed", seed},
          {"maps",
           {{{"kind", "maze"},
             {"count", 2},
             {"params", {{"size_x", 10}, {"size_y", 6}, {"size_z", 3}, {"p", 0.6}}}}}},
          {"problems_per_map", 1},
          {"min_problem_distance", 4},
          {"budget_iters", 200}};
}

json rrtstar_study(int n_trials) {
  return {{"name", "rrt-range"},
          {"frontend", "rrtstar"},
          {"params", {{"range", {{"low", 0.1}, {"high", 6.0}, {"log", true}}}}},
          {"start", {{"range", 0.1}}},
          {"spec", judged_spec(7)},
          {"held_out", {{"seed", 21}}},
          // Trajectory duration, not compute time, breaks ties: with iteration budgets it is as
          // deterministic as success, so the objective values must repeat exactly.
          {"objective", {{"cost", "duration_s"}}},
          {"n_trials", n_trials},
          {"seed", 3}};
}

// A front-end and a back-end of one pair in one joint search space: RRT*'s range and GCOPTER's
// time weight rho ("gcopter.rho"), judged on total success with GCOPTER, then trajectory duration
// (rho trades duration against control effort, so it moves the objective's tie-break).
json pair_study(int n_trials) {
  json s = rrtstar_study(n_trials);
  s["name"] = "rrt-range-gcopter-rho";
  s["backend"] = "gcopter";
  s["params"]["gcopter.rho"] = {{"low", 1.0}, {"high", 10000.0}, {"log", true}};
  s["start"]["gcopter.rho"] = 1.0;
  return s;
}

int64_t submit_study(httplib::Client& c, const json& study) {
  auto r = c.Post("/api/studies", study.dump(), "application/json");
  if (!r || r->status != 202)
    throw std::runtime_error("study refused: " + (r ? r->body : httplib::to_string(r.error())));
  return json::parse(r->body)["id"];
}

// Polls the study until it is final (the deadline is a generous bound for a loaded machine).
json wait_study(httplib::Client& c, int64_t id, int seconds = 1200) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  json s;
  while (std::chrono::steady_clock::now() < deadline) {
    s = body_json(c.Get(("/api/studies/" + std::to_string(id)).c_str()));
    const std::string status = s["status"];
    if (status == "done" || status == "failed" || status == "cancelled") return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return s;
}

TEST(Studies, BadRequestsAreRefusedNamingTheKey) {
  TempDir dir;
  ServerProcess server(dir.file("s.db"), {}, 1);
  auto c = server.client();
  const json good = rrtstar_study(4);
  auto with = [&](const std::string& key, const json& value) {
    json j = good;
    j[key] = value;
    return j;
  };
  json bad_spec = good;
  bad_spec["spec"].erase("maps");
  json many_maps = good;
  many_maps["spec"]["maps"][0]["count"] = 30000;
  json bad_held_out = good;
  bad_held_out["held_out"] = {{"maps", json::array()}};
  std::vector<std::pair<json, std::string>> cases = {
      {json::array(), "must be a study"},
      {with("colour", 1), "unknown key 'colour'"},
      {with("frontend", "rrt"), "unknown front-end 'rrt'"},
      {with("backend", "snap"), "unknown back-end 'snap'"},
      {with("params", json::object()), "'params' is required"},
      {with("params", {{"rang", json::object()}}), "no parameter 'rang'"},
      {with("params", {{"range", {{"low", 0.01}, {"high", 6}}}}), "leaves the declared range"},
      {with("params", {{"range", {{"low", 5}, {"high", 1}}}}), "low must be below high"},
      {with("params", {{"range", {{"low", 0.1}, {"high", 6}, {"step", 1}}}}), "unknown key 'step'"},
      {with("start", {{"range", 7}}), "start.range"},
      {with("start", {{"goal_bias", 0.1}}), "not a tuned parameter"},
      {with("n_trials", 0), "'n_trials'"},
      {with("n_trials", 100000), "'n_trials'"},
      {with("objective", {{"cost", "fun"}}), "objective.cost"},
      {bad_spec, "spec: "},
      {many_maps, "trials per parameter set"},
      {bad_held_out, "held_out: "},
  };
  // Several planners: a back-end's parameters are prefixed by it and need it as the study's
  // back-end; each planner's parameters are checked against its own ParamSpecs.
  const json pair = pair_study(4);
  auto pair_with = [&](const std::string& key, const json& value) {
    json j = pair;
    j["params"][key] = value;
    return j;
  };
  json no_backend = pair;
  no_backend.erase("backend");
  json pair_bad_start = pair;
  pair_bad_start["start"]["gcopter.rho"] = 0.5;
  json pair_unknown_start = pair;
  pair_unknown_start["start"]["gcopter.memory"] = 4;
  const std::vector<std::pair<json, std::string>> pair_cases = {
      {no_backend, "params.gcopter.rho: 'gcopter' is not a planner of this study"},
      {pair_with("altro.rho", json::object()), "params.altro.rho: 'altro' is not a planner"},
      {pair_with("gcopter.rhoo", json::object()), "params.gcopter.rhoo: gcopter has no parameter"},
      {pair_with("gcopter.rho", {{"low", -1}, {"high", 5}}),
       "params.gcopter.rho: the range [-1.0, 5.0] leaves the declared range"},
      {pair_with("rrtstar.range", json::object()),
       "params.rrtstar.range: rrtstar's 'range' is already tuned as 'range'"},
      {pair_with("gcopter.rho", {{"choices", {"a"}}}), "params.gcopter.rho: unknown key 'choices'"},
      {pair_bad_start, "start.gcopter.rho: 0.5 lies outside the tuned range"},
      {pair_unknown_start, "start: 'gcopter.memory' is not a tuned parameter"},
  };
  cases.insert(cases.end(), pair_cases.begin(), pair_cases.end());
  for (const auto& [body, words] : cases) {
    auto r = c.Post("/api/studies", body.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << body.dump();
    EXPECT_NE(r->body.find(words), std::string::npos) << words << " not in " << r->body;
  }
  EXPECT_EQ(c.Post("/api/studies", "{nope", "application/json")->status, 400);
  EXPECT_EQ(c.Get("/api/studies/99")->status, 404);
  EXPECT_EQ(c.Post("/api/studies/99/cancel", "", "application/json")->status, 404);
  EXPECT_EQ(c.Delete("/api/studies/99")->status, 404);
  // Nothing refused was stored.
  EXPECT_TRUE(body_json(c.Get("/api/studies"))["studies"].empty());
  const json openapi = body_json(c.Get("/api/openapi.json"));
  EXPECT_TRUE(openapi["paths"]["/api/studies"].contains("post"));
  EXPECT_TRUE(openapi["paths"]["/api/studies/{id}"].contains("delete"));
  EXPECT_TRUE(openapi["paths"]["/api/studies/{id}/cancel"].contains("post"));
}

TEST(Studies, SeededStudyIsReproducibleAndImprovesABadStart) {
  TempDir dir;
  ServerProcess server(dir.file("s.db"), {}, 2);
  auto c = server.client();
  const int n = 8;
  const int64_t a_id = submit_study(c, rrtstar_study(n));
  const int64_t b_id = submit_study(c, rrtstar_study(n));
  const json a = wait_study(c, a_id);
  const json b = wait_study(c, b_id);
  ASSERT_EQ(a["status"], "done") << a.dump();
  ASSERT_EQ(b["status"], "done") << b.dump();
  ASSERT_EQ(a["history"].size(), static_cast<size_t>(n));
  ASSERT_EQ(b["history"].size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const json& x = a["history"][i];
    const json& y = b["history"][i];
    EXPECT_EQ(x["number"], i);
    EXPECT_EQ(x["params"], y["params"]) << i;
    EXPECT_EQ(x["value"], y["value"]) << i;
    EXPECT_EQ(x["successes"], y["successes"]) << i;
    EXPECT_EQ(x["trials"], 2) << i;                     // two maps, one problem each
    EXPECT_NE(x["experiment_id"], y["experiment_id"]);  // judged twice, once per study
  }
  // Trial 0 is the start, and the start is bad; the best improves on it in success.
  const json& first = a["history"][0];
  EXPECT_DOUBLE_EQ(first["params"]["range"].get<double>(), 0.1);
  EXPECT_EQ(first["successes"], 0) << first.dump();
  ASSERT_TRUE(a["best"].is_object());
  EXPECT_GT(a["best"]["successes"].get<int>(), first["successes"].get<int>()) << a["best"].dump();
  EXPECT_GT(a["best"]["value"].get<double>(), first["value"].get<double>());
  // Best so far never decreases and ends at the best trial's value.
  double best = -1;
  for (const auto& h : a["history"]) {
    EXPECT_GE(h["best_value"].get<double>(), best);
    best = h["best_value"].get<double>();
  }
  EXPECT_EQ(best, a["best"]["value"].get<double>());
  // One tuned parameter carries all the explained variance.
  EXPECT_NEAR(a["importances"].value("range", 0.0), 1.0, 1e-9) << a["importances"].dump();
  // The held-out maps: both parameter sets judged on the same two other maps.
  ASSERT_TRUE(a["held_out"].is_object()) << a.dump();
  EXPECT_EQ(a["held_out"]["tuned"]["params"], a["best"]["params"]);
  EXPECT_EQ(a["held_out"]["start"]["params"], first["params"]);
  for (const char* k : {"start", "tuned"}) {
    const json& h = a["held_out"][k];
    EXPECT_EQ(h["trials"], 2);
    EXPECT_LE(h["wilson95"][0].get<double>(), h["rate"].get<double>());
    EXPECT_GE(h["wilson95"][1].get<double>(), h["rate"].get<double>());
    EXPECT_EQ(h["successes"], b["held_out"][k]["successes"]);
  }
  // Listed, and deleting a study deletes the experiments that judged it.
  EXPECT_EQ(body_json(c.Get("/api/studies"))["studies"].size(), 2u);
  const int64_t judged = a["history"][0]["experiment_id"];
  EXPECT_EQ(c.Get(("/api/experiments/" + std::to_string(judged)).c_str())->status, 200);
  EXPECT_EQ(c.Delete(("/api/studies/" + std::to_string(a_id)).c_str())->status, 204);
  EXPECT_EQ(c.Get(("/api/studies/" + std::to_string(a_id)).c_str())->status, 404);
  EXPECT_EQ(c.Get(("/api/experiments/" + std::to_string(judged)).c_str())->status, 404);
  EXPECT_EQ(
      c.Post(("/api/studies/" + std::to_string(b_id) + "/cancel").c_str(), "", "application/json")
          ->status,
      409);  // already done
}

TEST(Studies, ATwoPlannerStudyIsReproducibleAndSetsEachPlannersParameters) {
  TempDir dir;
  ServerProcess server(dir.file("s.db"), {}, 2);
  auto c = server.client();
  const int n = 6;
  const int64_t a_id = submit_study(c, pair_study(n));
  const int64_t b_id = submit_study(c, pair_study(n));
  const json a = wait_study(c, a_id);
  const json b = wait_study(c, b_id);
  ASSERT_EQ(a["status"], "done") << a.dump();
  ASSERT_EQ(b["status"], "done") << b.dump();
  ASSERT_EQ(a["history"].size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const json& x = a["history"][i];
    EXPECT_EQ(x["params"], b["history"][i]["params"]) << i;
    EXPECT_EQ(x["value"], b["history"][i]["value"]) << i;
    EXPECT_EQ(x["successes"], b["history"][i]["successes"]) << i;
    // One joint space: every trial sets both planners' parameters.
    ASSERT_TRUE(x["params"].contains("range")) << x.dump();
    ASSERT_TRUE(x["params"].contains("gcopter.rho")) << x.dump();
    // The judged experiment gave each planner its own: RRT*'s range as a front-end parameter,
    // rho as GCOPTER's back-end parameter, and judged the pair.
    const json e = body_json(
        c.Get(("/api/experiments/" + std::to_string(x["experiment_id"].get<int64_t>())).c_str()));
    const json& spec = e["spec"];
    EXPECT_EQ(spec["frontends"], json({"rrtstar"}));
    EXPECT_EQ(spec["backends"], json({"gcopter"}));
    EXPECT_EQ(spec["frontend_params"]["rrtstar"]["range"], x["params"]["range"]) << spec.dump();
    EXPECT_EQ(spec["backend_params"]["gcopter"]["rho"], x["params"]["gcopter.rho"]) << spec.dump();
    EXPECT_FALSE(spec["frontend_params"]["rrtstar"].contains("gcopter.rho"));
  }
  const json& first = a["history"][0];
  EXPECT_EQ(first["params"], json({{"range", 0.1}, {"gcopter.rho", 1.0}}));
  EXPECT_EQ(first["successes"], 0) << first.dump();  // the bad range solves neither map
  EXPECT_GT(a["best"]["successes"].get<int>(), 0) << a["best"].dump();
  // Importances over the joint space, one share per parameter.
  EXPECT_TRUE(a["importances"].contains("range")) << a["importances"].dump();
  EXPECT_TRUE(a["importances"].contains("gcopter.rho")) << a["importances"].dump();
  // The held-out runs judge both planners' best values.
  ASSERT_TRUE(a["held_out"].is_object()) << a.dump();
  EXPECT_EQ(a["held_out"]["tuned"]["params"], a["best"]["params"]);
  EXPECT_EQ(a["held_out"]["tuned"]["successes"], b["held_out"]["tuned"]["successes"]);
}

TEST(Studies, CancelStopsTheStudyAndItsRunningExperiment) {
  TempDir dir;
  ServerProcess server(dir.file("s.db"), {}, 1);
  auto c = server.client();
  const int64_t id = submit_study(c, rrtstar_study(50));
  // Wait for its first experiment to exist.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
  json s;
  while (std::chrono::steady_clock::now() < deadline) {
    s = body_json(c.Get(("/api/studies/" + std::to_string(id)).c_str()));
    if (!s["history"].empty() && s["history"][0]["experiment_id"].is_number()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_FALSE(s["history"].empty()) << s.dump();
  auto r =
      c.Post(("/api/studies/" + std::to_string(id) + "/cancel").c_str(), "", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["status"], "cancelled");
  const json after = wait_study(c, id, 5);
  EXPECT_EQ(after["status"], "cancelled");
  EXPECT_LT(after["history"].size(), 50u);
  // Its last experiment ends too (cancelled, or done if it finished first).
  const int64_t last = after["history"].back()["experiment_id"];
  const json e = testing_support::wait_final(c, last, 600);
  EXPECT_TRUE(e["status"] == "cancelled" || e["status"] == "done") << e.dump();
}

TEST(Studies, AStudyResumesAfterARestart) {
  TempDir dir;
  const std::string db = dir.file("s.db");
  const int n = 4;
  int64_t id = 0;
  json before;
  {
    ServerProcess server(db, {}, 1);
    auto c = server.client();
    json study = rrtstar_study(n);
    study.erase("held_out");
    id = submit_study(c, study);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
    while (std::chrono::steady_clock::now() < deadline) {
      before = body_json(c.Get(("/api/studies/" + std::to_string(id)).c_str()));
      if (before["progress"]["done"].get<int>() >= 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_GE(before["progress"]["done"].get<int>(), 1) << before.dump();
    EXPECT_EQ(server.stop(SIGTERM), 0);
  }
  ServerProcess server(db, {}, 1);
  auto c = server.client();
  const json after = wait_study(c, id);
  ASSERT_EQ(after["status"], "done") << after.dump();
  ASSERT_EQ(after["history"].size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(after["history"][i]["number"], i);
    EXPECT_TRUE(after["history"][i]["value"].is_number());
  }
  // What was finished before the restart is kept, not judged again.
  EXPECT_EQ(after["history"][0]["experiment_id"], before["history"][0]["experiment_id"]);
  EXPECT_EQ(after["history"][0]["value"], before["history"][0]["value"]);
}

}  // namespace
}  // namespace mpb

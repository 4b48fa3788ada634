// The acceptance run: a real `mpbench serve` on a temp DB, a small experiment end to end, and
// every read endpoint checked against what the trials say.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <future>
#include <map>
#include <set>
#include <thread>

#include "db/temp_dir.hpp"
#include "mpbench/db/sqlite.hpp"
#include "mpbench/experiment/trial_record.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

// Shared by the tests of this file: one server, one finished experiment (2 maps x 2 problems x
// 1 front-end x the registered back-ends, at most 2).
class ApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    server_ = new ServerProcess(dir_->file("api.db"));
    auto c = server_->client();
    // Whichever back-ends are registered (at most two), so the test follows the engine.
    const json planners = testing_support::body_json(c.Get("/api/planners"));
    for (const auto& b : planners["backends"])
      if (backends_.size() < 2) backends_.push_back(b["name"]);
    auto r = c.Post("/api/experiments", testing_support::small_spec("api", 2, 2, backends_).dump(),
                    "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    id_ = json::parse(r->body)["id"];
    experiment_ = testing_support::wait_final(c, id_);
    trials_ = testing_support::all_trials(c, id_);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static TempDir* dir_;
  static ServerProcess* server_;
  static int64_t id_;
  static json experiment_;
  static std::vector<json> trials_;
  static std::vector<std::string> backends_;
};
std::vector<std::string> ApiTest::backends_;
TempDir* ApiTest::dir_ = nullptr;
ServerProcess* ApiTest::server_ = nullptr;
int64_t ApiTest::id_ = 0;
json ApiTest::experiment_;
std::vector<json> ApiTest::trials_;

TEST_F(ApiTest, ExperimentFinishesWithMapsTimesProblemsTimesPairsTrials) {
  EXPECT_EQ(experiment_["status"], "done") << experiment_.dump();
  const size_t expected = 2u * 2u * 1u * backends_.size();  // maps x problems x pairs
  EXPECT_EQ(experiment_["progress"]["total"], expected);
  EXPECT_EQ(experiment_["progress"]["done"], expected);
  EXPECT_EQ(trials_.size(), expected);
  std::set<std::tuple<std::string, int, std::string, std::string>> identities;
  for (const auto& t : trials_)
    identities.insert({t["map_uid"].get<std::string>(), t["problem_index"].get<int>(),
                       t["frontend"].get<std::string>(), t["backend"].get<std::string>()});
  EXPECT_EQ(identities.size(), trials_.size());
  EXPECT_FALSE(experiment_["started"].is_null());
  EXPECT_FALSE(experiment_["finished"].is_null());
}

TEST_F(ApiTest, TrialsFilterByMapIdReturnsExactlyThatMapsTrials) {
  auto c = server_->client();
  std::map<int64_t, size_t> per_map;
  for (const auto& t : trials_) per_map[t["map_id"].get<int64_t>()]++;
  ASSERT_EQ(per_map.size(), 2u);
  for (const auto& [map_id, count] : per_map) {
    const json page = testing_support::body_json(c.Get(
        ("/api/experiments/" + std::to_string(id_) + "/trials?map_id=" + std::to_string(map_id))
            .c_str()));
    EXPECT_EQ(page["total"], count);
    for (const auto& t : page["trials"]) EXPECT_EQ(t["map_id"], map_id);
  }
}

// An offset skips index entries one by one: up to 10,000 it pages, deeper it is refused with a
// message that names the keyset parameter instead.
TEST_F(ApiTest, TrialOffsetsPageUpToTheCapAndDeeperOnesPointToAfter) {
  auto c = server_->client();
  const std::string base = "/api/experiments/" + std::to_string(id_) + "/trials?limit=1&offset=";
  const json second = testing_support::body_json(c.Get((base + "1").c_str()));
  ASSERT_EQ(second["trials"].size(), 1u);
  EXPECT_EQ(second["trials"][0]["id"], trials_.at(1)["id"]);
  const json beyond = testing_support::body_json(c.Get((base + "10000").c_str()));
  EXPECT_TRUE(beyond["trials"].empty());
  EXPECT_EQ(beyond["total"], trials_.size());
  auto deep = c.Get((base + "10001").c_str());
  ASSERT_TRUE(deep);
  EXPECT_EQ(deep->status, 400);
  EXPECT_NE(deep->body.find("after="), std::string::npos) << deep->body;
}

TEST_F(ApiTest, SummaryEqualsNumbersRecomputedFromTrials) {
  auto c = server_->client();
  auto s = testing_support::body_json(
      c.Get(("/api/experiments/" + std::to_string(id_) + "/summary").c_str()));
  EXPECT_EQ(s["trials"], trials_.size());
  EXPECT_EQ(s["experiment_id"], id_);
  // Table I: per (map kind, front-end), the front-end success rate; per back-end, total success.
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> fe_rate;
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<int, int>> total_rate;
  std::map<std::pair<std::string, std::string>, std::vector<double>> total_ms, duration;
  for (const auto& t : trials_) {
    auto& f = fe_rate[{t["map_kind"], t["frontend"]}];
    f.first += t["frontend_success"].get<bool>();
    f.second += 1;
    auto& r = total_rate[{t["map_kind"], t["frontend"], t["backend"]}];
    r.first += t["success"].get<bool>();
    r.second += 1;
    if (t["success"].get<bool>()) {
      auto num = [&](const char* k) { return t[k].is_number() ? t[k].get<double>() : 0.0; };
      total_ms[{t["frontend"], t["backend"]}].push_back(num("frontend_ms") + num("corridor_ms") +
                                                        num("backend_ms"));
      duration[{t["frontend"], t["backend"]}].push_back(t["duration_s"]);
    }
  }
  ASSERT_EQ(s["success"].size(), fe_rate.size());
  for (const auto& row : s["success"]) {
    const auto& f = fe_rate.at({row["map_kind"], row["frontend"]});
    EXPECT_DOUBLE_EQ(row["frontend_success"].get<double>(), double(f.first) / f.second);
    for (const auto& [be, rate] : row["total_success"].items()) {
      const auto& r = total_rate.at({row["map_kind"], row["frontend"], be});
      EXPECT_DOUBLE_EQ(rate.get<double>(), double(r.first) / r.second) << be;
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  for (const auto& row : s["performance"])
    for (const auto& [be, perf] : row["backends"].items()) {
      const auto key = std::make_pair(row["frontend"].get<std::string>(), be);
      EXPECT_EQ(perf["runs"].get<size_t>(), total_ms[key].size()) << be;
      if (total_ms[key].empty()) {
        EXPECT_TRUE(perf["total_ms"].is_null());
      } else {
        EXPECT_NEAR(perf["total_ms"].get<double>(), mean(total_ms[key]), 1e-9);
        EXPECT_NEAR(perf["duration_s"].get<double>(), mean(duration[key]), 1e-9);
      }
    }
  // A filtered summary covers only its trials, and a second request is served the same bytes.
  auto path = "/api/experiments/" + std::to_string(id_) + "/summary?backend=gcopter";
  auto a = c.Get(path.c_str());
  auto b = c.Get(path.c_str());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->body, b->body);
  EXPECT_EQ(json::parse(a->body)["trials"], trials_.size() / backends_.size());
}

TEST_F(ApiTest, CsvHasOneRowPerTrial) {
  auto c = server_->client();
  auto r = c.Get(("/api/experiments/" + std::to_string(id_) + "/results.csv").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/csv", 0), 0u);
  size_t lines = 0;
  for (char ch : r->body) lines += ch == '\n';
  EXPECT_EQ(lines, trials_.size() + 1);  // header + one row each
  EXPECT_EQ(r->body.rfind("id,experiment_id,", 0), 0u);
}

// The trial record's field table is the one description: the API's trials, the CSV header and
// the OpenAPI schema all list exactly its fields (and the CSV's cells read back as the trial's).
TEST_F(ApiTest, TrialsCsvAndOpenApiAgreeWithTheFieldTable) {
  auto c = server_->client();
  std::set<std::string> expected = {"id", "experiment_id", "map_id"};
  for (const auto& f : trial_fields()) expected.insert(std::string(f.name));
  for (const auto& t : trials_) {
    std::set<std::string> keys;
    for (const auto& [k, v] : t.items()) keys.insert(k);
    EXPECT_EQ(keys, expected);
  }
  const json openapi = testing_support::body_json(c.Get("/api/openapi.json"));
  std::set<std::string> schema;
  for (const auto& [k, v] : openapi["components"]["schemas"]["Trial"]["properties"].items())
    schema.insert(k);
  EXPECT_EQ(schema, expected);

  auto r = c.Get(("/api/experiments/" + std::to_string(id_) + "/results.csv").c_str());
  ASSERT_TRUE(r);
  std::vector<std::string> header = {"id", "experiment_id", "map_id"};
  for (const auto& col : flat_columns()) header.push_back(col.name);
  const std::string first_line = r->body.substr(0, r->body.find('\n'));
  std::string joined;
  for (const auto& h : header) joined += (joined.empty() ? "" : ",") + h;
  EXPECT_EQ(first_line, joined);
  // The first data row: its seed and success cells are the first trial's.
  const std::string row = r->body.substr(
      first_line.size() + 1, r->body.find('\n', first_line.size() + 1) - first_line.size() - 1);
  std::vector<std::string> cells;
  size_t start = 0;
  for (size_t i = 0; i <= row.size(); ++i)
    if (i == row.size() ||
        (row[i] == ',' && std::count(row.begin() + start, row.begin() + i, '"') % 2 == 0)) {
      cells.push_back(row.substr(start, i - start));
      start = i + 1;
    }
  ASSERT_EQ(cells.size(), header.size()) << row;
  std::map<std::string, std::string> by_name;
  for (size_t i = 0; i < header.size(); ++i) by_name[header[i]] = cells[i];
  const json& t = trials_.front();
  EXPECT_EQ(by_name["id"], std::to_string(t["id"].get<int64_t>()));
  EXPECT_EQ(by_name["seed"], std::to_string(t["seed"].get<int64_t>()));
  EXPECT_EQ(by_name["success"], t["success"].get<bool>() ? "true" : "false");
  EXPECT_EQ(by_name["frontend"], t["frontend"].get<std::string>());
}

TEST_F(ApiTest, OmplExportOpensWithSqliteAndHasTheSchemaAndRows) {
  auto c = server_->client();
  auto r = c.Get(("/api/experiments/" + std::to_string(id_) + "/export/ompl").c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/x-sqlite3");
  const std::string file = dir_->file("export.db");
  std::ofstream(file, std::ios::binary) << r->body;
  db::Connection x(file);
  auto count = [&](const char* table) {
    db::Statement st(x, std::string("SELECT COUNT(*) FROM ") + table);
    st.step();
    return st.int64(0);
  };
  for (const char* t : {"experiments", "plannerConfigs", "enums", "runs", "progress"}) {
    db::Statement st(x, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?");
    st.bind(1, t);
    EXPECT_TRUE(st.step()) << t;
  }
  EXPECT_EQ(count("runs"), static_cast<int64_t>(trials_.size()));
  EXPECT_EQ(count("plannerConfigs"), static_cast<int64_t>(backends_.size()));  // jps+<back-end>
  EXPECT_EQ(count("experiments"), 1);                                          // one map kind
  db::Statement rc(x, "SELECT runcount FROM experiments");
  rc.step();
  EXPECT_EQ(rc.int64(0), static_cast<int64_t>(trials_.size() / backends_.size()));
  db::Statement solved(x, "SELECT SUM(solved) FROM runs");
  solved.step();
  int64_t succeeded = 0;
  for (const auto& t : trials_) succeeded += t["success"].get<bool>();
  EXPECT_EQ(solved.int64(0), succeeded);
  // The columns land where they belong: the paper's energy and the seed, summed both ways.
  db::Statement sums(x,
                     "SELECT TOTAL(rotor_cubed_integral), TOTAL(max_tracking_error), "
                     "TOTAL(seed), TOTAL(problem_index) FROM runs");
  sums.step();
  double energy = 0, max_error = 0, seeds = 0, problems = 0;
  for (const auto& t : trials_) {
    if (t["rotor_cubed_integral"].is_number()) energy += t["rotor_cubed_integral"].get<double>();
    if (t["max_tracking_error_m"].is_number()) max_error += t["max_tracking_error_m"].get<double>();
    seeds += t["seed"].get<double>();
    problems += t["problem_index"].get<double>();
  }
  EXPECT_GT(energy, 0);
  EXPECT_NEAR(sums.real(0), energy, 1e-9 * energy);
  EXPECT_NEAR(sums.real(1), max_error, 1e-9 * max_error + 1e-12);
  EXPECT_NEAR(sums.real(2), seeds, 1e-9 * seeds);
  EXPECT_EQ(sums.real(3), problems);
}

TEST_F(ApiTest, TrialWithArtifactsAndMapsWithVoxelsAndEcs) {
  auto c = server_->client();
  const int64_t trial_id = trials_.front()["id"];
  auto t = testing_support::body_json(c.Get(("/api/trials/" + std::to_string(trial_id)).c_str()));
  EXPECT_EQ(t["id"], trial_id);
  ASSERT_TRUE(t["artifacts"].is_object()) << t.dump().substr(0, 300);
  EXPECT_TRUE(t["artifacts"].contains("frontend_path"));
  const int64_t map_id = t["map_id"];
  auto m = testing_support::body_json(c.Get(("/api/maps/" + std::to_string(map_id)).c_str()));
  EXPECT_EQ(m["uid"], t["map_uid"]);
  EXPECT_EQ(m["kind"], "maze");
  EXPECT_TRUE(m["ecs"].is_object());
  auto v = testing_support::body_json(
      c.Get(("/api/maps/" + std::to_string(map_id) + "/voxels").c_str()));
  const auto dims = v["dims"];
  EXPECT_EQ(dims, m["dims"]);
  const int64_t cells = dims[0].get<int64_t>() * dims[1].get<int64_t>() * dims[2].get<int64_t>();
  ASSERT_FALSE(v["occupied"].empty());
  EXPECT_LT(v["occupied"].back().get<int64_t>(), cells);
  auto maps = testing_support::body_json(c.Get("/api/maps"));
  EXPECT_EQ(maps["total"], 2);  // each generated map stored once
  auto ecs =
      testing_support::body_json(c.Get(("/api/ecs?experiment_id=" + std::to_string(id_)).c_str()));
  ASSERT_EQ(ecs["maps"].size(), 2u);
  for (const auto& row : ecs["maps"]) {
    EXPECT_EQ(row["pairs_total"], backends_.size());
    EXPECT_LE(row["pairs_succeeded"].get<size_t>(), backends_.size());
  }
}

TEST_F(ApiTest, PlannersHealthOpenApiAndStaticFiles) {
  auto c = server_->client();
  auto p = testing_support::body_json(c.Get("/api/planners"));
  EXPECT_FALSE(p["frontends"].empty());
  EXPECT_FALSE(p["backends"].empty());
  EXPECT_FALSE(p["generators"].empty());
  auto h = testing_support::body_json(c.Get("/api/health"));
  EXPECT_EQ(h["status"], "ok");
  auto o = testing_support::body_json(c.Get("/api/openapi.json"));
  EXPECT_EQ(o["openapi"], "3.0.3");
  EXPECT_TRUE(o["paths"].contains("/api/experiments/{id}/summary"));
  EXPECT_TRUE(o["paths"]["/api/experiments"].contains("post"));
  // The dashboard: / is index.html; modules are text/javascript.
  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->get_header_value("Content-Type").rfind("text/html", 0), 0u);
  auto unknown = c.Get("/api/nothing-here");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(json::parse(unknown->body)["error"]["code"], "not_found");
}

TEST_F(ApiTest, EventStreamDeliversExperimentEvents) {
  // Subscribe, then submit: the stream must carry that experiment's events. The hub queues its
  // ": connected" hello when it registers the stream, so the submit waits for that state (not for
  // a fixed time, which under load could pass before the subscription exists).
  std::string received;
  std::atomic<bool> got{false};
  std::promise<void> subscribed;
  std::thread reader([&] {
    auto c = server_->client();
    bool hello = false;
    c.Get("/api/events", [&](const char* data, size_t n) {
      received.append(data, n);
      if (!hello && received.find(": connected") != std::string::npos) {
        hello = true;
        subscribed.set_value();
      }
      if (received.find("event: experiment") != std::string::npos) {
        got = true;
        return false;  // stop reading
      }
      return true;
    });
    if (!hello) subscribed.set_value();  // the stream failed: let the test report it
  });
  subscribed.get_future().wait();
  auto c = server_->client();
  auto r = c.Post("/api/experiments", testing_support::small_spec("events", 1, 1).dump(),
                  "application/json");
  ASSERT_TRUE(r);
  const int64_t id = json::parse(r->body)["id"];
  testing_support::wait_final(c, id);
  reader.join();
  EXPECT_TRUE(got) << received;
  EXPECT_NE(received.find("\"id\":" + std::to_string(id)), std::string::npos) << received;
}

}  // namespace
}  // namespace mpb

// Results: trials (paged, filtered), summary (Tables I and II), CSV, OMPL export, one trial
// with its trajectories, and the ECS scatter.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app.hpp"
#include "mpbench/db/ecs_scatter.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/ompl_export.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/paper_comparison.hpp"
#include "mpbench/experiment/summary.hpp"
#include "mpbench/server/csv.hpp"

namespace mpb::server {

namespace {

void require_experiment(App& app, int64_t id) {
  const bool found =
      app.db.read([&](db::Connection& c) { return db::get_experiment(c, id).has_value(); });
  if (!found) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(id));
}

db::TrialFilter filter_of(const httplib::Request& req) {
  db::TrialFilter f;
  f.map_kind = query_str(req, "map_kind");
  f.frontend = query_str(req, "frontend");
  f.backend = query_str(req, "backend");
  if (req.has_param("success")) {
    const std::string s = req.get_param_value("success");
    if (s == "true" || s == "1")
      f.success = true;
    else if (s == "false" || s == "0")
      f.success = false;
    else
      throw ApiError(ErrorCode::bad_request, "success must be true or false, got '" + s + "'");
  }
  if (req.has_param("map_id")) f.map_id = query_int(req, "map_id", 0, 1, INT64_MAX);
  f.after = query_int(req, "after", 0, 0, INT64_MAX);
  f.limit = query_int(req, "limit", 100, 1, 10000);
  f.offset = query_int(req, "offset", 0, 0, INT64_MAX);
  return f;
}

// Every result line of the experiment that passes `f`, read 10,000 trials at a time.
std::vector<nlohmann::json> result_lines(App& app, int64_t id, db::TrialFilter f) {
  std::vector<nlohmann::json> lines;
  f.limit = 10000;
  f.offset = 0;
  for (;;) {
    auto trials = app.db.read([&](db::Connection& c) { return db::list_trials(c, id, f); });
    for (const auto& t : trials) lines.push_back(to_json(t.record));
    if (trials.size() < static_cast<size_t>(f.limit)) break;
    f.after = trials.back().id;
  }
  return lines;
}

}  // namespace

void list_trials(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  require_experiment(app, id);
  const auto f = filter_of(req);
  nlohmann::json trials = nlohmann::json::array();
  int64_t total = 0;
  app.db.read([&](db::Connection& c) {
    for (const auto& t : db::list_trials(c, id, f)) trials.push_back(db::to_api_json(t));
    total = db::count_trials_matching(c, id, f);
  });
  send_json(res, {{"trials", std::move(trials)}, {"total", total}});
}

void get_summary(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  require_experiment(app, id);
  auto f = filter_of(req);
  f.after = 0;
  const std::string key = "summary:" + std::to_string(id) + ":" + f.map_kind + ":" + f.frontend +
                          ":" + f.backend + ":" +
                          (f.map_id ? std::to_string(*f.map_id) : std::string());
  const auto version =
      app.db.read([&](db::Connection& c) { return db::experiment_results_version(c, id); });
  const std::string body = app.cache.get(key, version, [&] {
    auto summary = summarize_lines(result_lines(app, id, f));
    summary["experiment_id"] = id;
    return summary.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  });
  res.set_content(body, "application/json");
}

// The summary beside the paper's Tables I and II (paper_comparison.hpp), same filters.
void get_paper_comparison(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  require_experiment(app, id);
  auto f = filter_of(req);
  f.after = 0;
  const std::string key =
      "paper:" + std::to_string(id) + ":" + f.map_kind + ":" + f.frontend + ":" + f.backend;
  const auto version =
      app.db.read([&](db::Connection& c) { return db::experiment_results_version(c, id); });
  const std::string body = app.cache.get(key, version, [&] {
    auto comparison = to_json(compare_with_paper(summarize_lines(result_lines(app, id, f))));
    comparison["experiment_id"] = id;
    return comparison.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  });
  res.set_content(body, "application/json");
}

void get_results_csv(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  require_experiment(app, id);
  std::string out = csv_header();
  db::TrialFilter f = filter_of(req);
  f.limit = 10000;
  f.offset = 0;
  // Pages by id so memory holds one page of parsed trials at a time.
  for (;;) {
    auto page = app.db.read([&](db::Connection& c) { return db::list_trials(c, id, f); });
    for (const auto& t : page) out += csv_row(t);
    if (page.size() < static_cast<size_t>(f.limit)) break;
    f.after = page.back().id;
  }
  res.set_header("Content-Disposition",
                 "attachment; filename=\"experiment-" + std::to_string(id) + ".csv\"");
  res.set_content(out, "text/csv; charset=utf-8");
}

void get_ompl_export(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  require_experiment(app, id);
  namespace fs = std::filesystem;
  static std::atomic<uint64_t> counter{0};
  const fs::path tmp = fs::temp_directory_path() / ("mpbench-ompl-" + std::to_string(::getpid()) +
                                                    "-" + std::to_string(++counter) + ".db");
  std::string bytes;
  try {
    app.db.read([&](db::Connection& c) { db::export_ompl(c, id, tmp.string()); });
    std::ifstream in(tmp, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    bytes = s.str();
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::remove(tmp, ec);
  res.set_header("Content-Disposition",
                 "attachment; filename=\"experiment-" + std::to_string(id) + "-ompl.db\"");
  res.set_content(bytes, "application/x-sqlite3");
}

void get_trial(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  std::optional<db::StoredTrial> trial;
  std::optional<nlohmann::json> artifacts;
  app.db.read([&](db::Connection& c) {
    trial = db::get_trial(c, id);
    if (trial) artifacts = db::get_trajectory(c, id);
  });
  if (!trial) throw ApiError(ErrorCode::not_found, "no trial " + std::to_string(id));
  nlohmann::json body = db::to_api_json(*trial);
  body["artifacts"] = artifacts ? *artifacts : nlohmann::json(nullptr);
  send_json(res, body);
}

void get_ecs(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = query_int(req, "experiment_id", 0, 0, INT64_MAX);
  if (id != 0) require_experiment(app, id);
  const std::string version =
      app.db.read([](db::Connection& c) { return db::results_and_maps_version(c); });
  const std::string body = app.cache.get("ecs:" + std::to_string(id), version, [&] {
    return app.db.read([&](db::Connection& c) { return db::ecs_scatter(c, id); }).dump();
  });
  res.set_content(body, "application/json");
}

}  // namespace mpb::server

// Results: trials (paged, filtered), summary (Tables I and II), CSV, OMPL export, one trial
// with its trajectories (the ECS scatter: handlers_ecs.cpp).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app.hpp"
#include "experiment_cache.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/ompl_export.hpp"
#include "mpbench/db/summary.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/paper_comparison.hpp"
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
  if (f.offset > db::kMaxTrialOffset)
    throw ApiError(ErrorCode::bad_request,
                   "offset " + std::to_string(f.offset) + " is deeper than " +
                       std::to_string(db::kMaxTrialOffset) +
                       ": page with after=<the last trial id of the previous page> instead "
                       "(the same cost at any depth)");
  return f;
}

std::string trials_filter_key(const db::TrialFilter& f) {
  return f.map_kind + "|" + f.frontend + "|" + f.backend + "|" +
         (f.success ? (*f.success ? "1" : "0") : "") + "|" +
         (f.map_id ? std::to_string(*f.map_id) : std::string());
}

std::string summary_key(int64_t id, const db::TrialFilter& f) {
  return "summary:" + std::to_string(id) + ":" + trials_filter_key(f);
}

// The count of `f` from a summary already computed (in memory or stored) that covers it: the
// summary of f's own map kind / front-end / back-end, else the experiment's whole summary.
std::optional<int64_t> count_from_stored_summary(App& app, int64_t id, const db::TrialFilter& f,
                                                 const std::string& version) {
  if (f.map_id) return std::nullopt;
  db::TrialFilter same_columns;
  same_columns.map_kind = f.map_kind;
  same_columns.frontend = f.frontend;
  same_columns.backend = f.backend;
  for (const db::TrialFilter& of : {same_columns, db::TrialFilter{}}) {
    const auto body = stored_experiment_answer(app, id, summary_key(id, of), version);
    if (!body) continue;
    const auto summary = nlohmann::json::parse(*body, nullptr, false);
    if (summary.is_discarded()) continue;
    if (auto n = db::count_from_summary(summary, of, f)) return n;
  }
  return std::nullopt;
}

}  // namespace

void send_versioned(const httplib::Request& req, httplib::Response& res, const std::string& version,
                    std::string body) {
  const std::string etag = "\"" + version + "\"";
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "no-cache");
  if (req.get_header_value("If-None-Match") == etag) {
    res.status = 304;
    return;
  }
  res.set_content(std::move(body), "application/json");
}

std::string experiment_version(App& app, int64_t id) {
  std::string version;
  const bool found = app.db.read([&](db::Connection& c) {
    if (!db::experiment_exists(c, id)) return false;
    version = db::experiment_results_version(c, id);
    return true;
  });
  if (!found) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(id));
  return version;
}

void list_trials(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  const std::string version = experiment_version(app, id);  // 404 before any 400
  const auto f = filter_of(req);
  // The total of the filter is a count over the experiment's trials: kept until one is added,
  // and summed from a summary's groups when one that covers the filter is at hand.
  const std::string total =
      app.cache.get("count:" + std::to_string(id) + ":" + trials_filter_key(f), version, [&] {
        db::TrialFilter all = f;
        all.after = 0;
        if (auto n = count_from_stored_summary(app, id, all, version)) return std::to_string(*n);
        return std::to_string(
            app.db.read([&](db::Connection& c) { return db::count_trials_matching(c, id, all); }));
      });
  const int64_t matching = std::stoll(total);
  nlohmann::json trials = nlohmann::json::array();
  // A filter that matches nothing (a map kind the experiment lacks) needs no listing, which
  // would otherwise walk the experiment's index to the end to find no row.
  if (matching > 0) {
    app.db.read([&](db::Connection& c) {
      for (const auto& t : db::list_trials(c, id, f)) trials.push_back(db::to_api_json(t));
    });
  }
  send_json(res, {{"trials", std::move(trials)}, {"total", matching}});
}

void get_summary(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  // The warm path: one database read (existence and version), then the cache.
  const std::string version = experiment_version(app, id);
  auto f = filter_of(req);
  std::string body = experiment_answer(app, id, summary_key(id, f), version, [&] {
    auto summary = app.db.read([&](db::Connection& c) { return db::experiment_summary(c, id, f); });
    summary["experiment_id"] = id;
    return json_text(summary);
  });
  send_versioned(req, res, version, std::move(body));
}

// The summary beside the paper's Tables I and II (paper_comparison.hpp), same filters.
void get_paper_comparison(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  const std::string version = experiment_version(app, id);
  auto f = filter_of(req);
  f.after = 0;
  std::string body = experiment_answer(
      app, id, "paper:" + std::to_string(id) + ":" + trials_filter_key(f), version, [&] {
        const auto summary =
            app.db.read([&](db::Connection& c) { return db::experiment_summary(c, id, f); });
        auto comparison = to_json(compare_with_paper(summary));
        comparison["experiment_id"] = id;
        return json_text(comparison);
      });
  send_versioned(req, res, version, std::move(body));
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

}  // namespace mpb::server

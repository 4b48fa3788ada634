// Plot aggregates: the server reduces an experiment's trials (up to millions) to the few numbers
// each figure draws, cached per experiment and filter until the experiment gets a new trial.
#include "handlers_plots.hpp"

#include "experiment_cache.hpp"

#include "mpbench/db/distributions.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/paired_comparison.hpp"
#include "mpbench/db/plot_metrics.hpp"
#include "mpbench/db/success_by_ecs.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::server {

namespace {

// The experiment page's filters: map kind, front-end, back-end.
db::TrialFilter plot_filter(const httplib::Request& req) {
  db::TrialFilter f;
  f.map_kind = query_str(req, "map_kind");
  f.frontend = query_str(req, "frontend");
  f.backend = query_str(req, "backend");
  return f;
}

std::string plot_filter_key(const db::TrialFilter& f) {
  return f.map_kind + "\n" + f.frontend + "\n" + f.backend;
}

const db::PlotMetric& metric_param(const httplib::Request& req, const char* name) {
  const std::string m = req.has_param(name) ? req.get_param_value(name) : "total_ms";
  const db::PlotMetric* metric = db::find_plot_metric(m);
  if (!metric)
    throw ApiError(ErrorCode::bad_request, std::string("query parameter '") + name +
                                               "' must be one of " + db::plot_metric_names() +
                                               ", got '" + m + "'");
  return *metric;
}

// "jps/gcopter" -> {jps, gcopter}.
db::PlannerPair pair_param(const httplib::Request& req, const char* name) {
  const std::string s = query_str(req, name);
  const auto slash = s.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == s.size() ||
      s.find('/', slash + 1) != std::string::npos)
    throw ApiError(ErrorCode::bad_request,
                   std::string("query parameter '") + name +
                       "' must be a planner pair 'frontend/backend', got '" + s + "'");
  return {s.substr(0, slash), s.substr(slash + 1)};
}

// The aggregate `compute` makes over the experiment's trials, as the response body: cached (in
// memory and in the database, experiment_cache.hpp) under `key` until the experiment gets a new
// trial, with the experiment's id added.
template <typename Compute>
void send_aggregate(App& app, int64_t id, const std::string& key, httplib::Response& res,
                    Compute&& compute) {
  const std::string version = experiment_version(app, id);
  const std::string body = experiment_answer(app, id, key, version, [&] {
    nlohmann::json out = app.db.read([&](db::Connection& c) { return compute(c); });
    out["experiment_id"] = id;
    return json_text(out);
  });
  res.set_content(body, "application/json");
}

}  // namespace

void get_distributions(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  const db::PlotMetric& metric = metric_param(req, "metric");
  const db::TrialFilter f = plot_filter(req);
  const std::string key =
      "distributions:" + std::to_string(id) + ":" + plot_filter_key(f) + ":" + metric.name;
  send_aggregate(app, id, key, res,
                 [&](db::Connection& c) { return db::metric_distribution(c, id, f, metric); });
}

void get_success_by_ecs(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  const int bins = static_cast<int>(query_int(req, "bins", db::kDefaultEcsBins, 1, 50));
  const db::TrialFilter f = plot_filter(req);
  const std::string key = "success-by-ecs:" + std::to_string(id) + ":" + plot_filter_key(f) + ":" +
                          std::to_string(bins);
  send_aggregate(app, id, key, res,
                 [&](db::Connection& c) { return db::success_by_ecs(c, id, f, bins); });
}

void get_paired_comparison(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  db::PairedQuery q;
  q.a = pair_param(req, "a");
  q.b = pair_param(req, "b");
  q.metric = metric_param(req, "metric").name;
  q.map_kind = query_str(req, "map_kind");
  q.tie = query_number(req, "tie", q.tie);
  if (q.tie < 0 || q.tie > 0.5)
    throw ApiError(ErrorCode::bad_request, "query parameter 'tie' must be in [0, 0.5], got '" +
                                               req.get_param_value("tie") + "'");
  q.max_points = query_int(req, "points", q.max_points, 0, 20000);
  const std::string key = "paired:" + std::to_string(id) + ":" + q.a.frontend + "/" + q.a.backend +
                          ":" + q.b.frontend + "/" + q.b.backend + ":" + q.metric + ":" +
                          q.map_kind + ":" + std::to_string(q.tie) + ":" +
                          std::to_string(q.max_points);
  send_aggregate(app, id, key, res,
                 [&](db::Connection& c) { return db::paired_comparison(c, id, q); });
}

}  // namespace mpb::server

// The whole API in one table (docs/api.md), one wrapper that turns every failure into
// {"error":{"code","message"}}, the token check and the error handler for httplib's own errors.
#include <regex>

#include "app.hpp"
#include "handlers_plots.hpp"
#include "http_server.hpp"

namespace mpb::server {

const std::vector<Route>& routes() {
  // clang-format off
  static const std::vector<Route> table = {
    {"GET",    "/api/health",                            get_health,        "Liveness, version, queue counts",        200},
    {"GET",    "/api/planners",                          get_planners,      "Front-ends, back-ends, generators and their parameters", 200},
    {"GET",    "/api/openapi.json",                      get_openapi,       "This API as OpenAPI 3",                  200},
    {"GET",    "/api/maps",                              list_maps,         "Maps, paged, filterable by kind",        200},
    {"POST",   "/api/maps",                              post_map,          "Generate a map from kind, params, seed", 201},
    {"POST",   "/api/maps/upload",                       upload_map,        "Voxelise an uploaded point cloud",       201},
    {"GET",    "/api/maps/{id}",                         get_map,           "One map with its ECS",                   200},
    {"GET",    "/api/maps/{id}/voxels",                  get_map_voxels,    "Occupied cells for the 3-D viewer",      200},
    {"POST",   "/api/experiments",                       post_experiment,   "Submit an experiment spec (queued)",     202},
    {"GET",    "/api/experiments",                       list_experiments,  "Experiments, newest first",              200},
    {"GET",    "/api/experiments/{id}",                  get_experiment,    "One experiment with progress",           200},
    {"POST",   "/api/experiments/{id}/cancel",           cancel_experiment, "Cancel the remaining tasks",             200},
    {"DELETE", "/api/experiments/{id}",                  delete_experiment, "Delete an experiment and its trials",    204},
    {"GET",    "/api/experiments/{id}/trials",           list_trials,       "Trials, paged and filtered",             200},
    {"GET",    "/api/experiments/{id}/summary",          get_summary,       "Tables I and II of the paper",           200},
    {"GET",    "/api/experiments/{id}/paper",            get_paper_comparison, "Tables I and II beside the paper's (Wilson 95 %)", 200},
    {"GET",    "/api/experiments/{id}/distributions",    get_distributions, "A metric's distribution per pair (quantile sketches)", 200},
    {"GET",    "/api/experiments/{id}/success-by-ecs",   get_success_by_ecs, "Success counts per ECS bin, pair and front-end", 200},
    {"GET",    "/api/experiments/{id}/paired",           get_paired_comparison, "Two pairs on their common problems", 200},
    {"GET",    "/api/experiments/{id}/results.csv",      get_results_csv,   "One CSV row per trial",                  200},
    {"GET",    "/api/experiments/{id}/export/ompl",      get_ompl_export,   "SQLite file in OMPL's benchmark schema", 200},
    {"GET",    "/api/trials/{id}",                       get_trial,         "One trial with its trajectories",        200},
    {"GET",    "/api/ecs",                               get_ecs,           "Every map's ECS with success counts",    200},
    {"GET",    "/api/recommend",                         get_recommendation, "Planner pairs ranked on the ECS-nearest maps", 200},
    {"POST",   "/api/studies",                           post_study,        "Submit a tuning study (queued)",         202},
    {"GET",    "/api/studies",                           list_studies,      "Tuning studies, newest first",           200},
    {"GET",    "/api/studies/{id}",                      get_study,         "A study: history, best, importances, held-out", 200},
    {"POST",   "/api/studies/{id}/cancel",               cancel_study,      "Cancel a study and its running experiment", 200},
    {"DELETE", "/api/studies/{id}",                      delete_study,      "Delete a study and its experiments",     204},
    {"GET",    "/api/events",                            get_events,        "Server-sent events: progress, status",   200},
  };
  // clang-format on
  return table;
}

namespace {

void fail(httplib::Response& res, ErrorCode code, const std::string& message) {
  res.status = http_status(code);
  res.set_content(error_body(code, message), "application/json");
}

void guarded(App& app, Handler handler, const httplib::Request& req, httplib::Response& res) {
  try {
    handler(app, req, res);
  } catch (const ApiError& e) {
    fail(res, e.code, e.what());
  } catch (const nlohmann::json::exception& e) {
    fail(res, ErrorCode::bad_request, std::string("invalid JSON value: ") + e.what());
  } catch (const std::exception& e) {
    fail(res, ErrorCode::internal, e.what());
  } catch (...) {
    fail(res, ErrorCode::internal, "unknown error");
  }
}

// "/api/maps/{id}" -> "/api/maps/(\d+)" (httplib 0.11 matches whole paths by regex).
std::string to_pattern(const std::string& path) {
  return std::regex_replace(path, std::regex(R"(\{[a-z_]+\})"), R"((\d+))");
}

bool constant_time_equal(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

httplib::Server::HandlerResponse check_access(const App& app, const httplib::Request& req,
                                              httplib::Response& res) {
  using R = httplib::Server::HandlerResponse;
  if (app.config.tokens.empty()) return R::Unhandled;
  const bool read = req.method == "GET" || req.method == "HEAD" || req.method == "OPTIONS";
  const bool api = req.path.rfind("/api/", 0) == 0;
  // Health stays open for probes; the dashboard's own files are public code either way.
  const bool needs = !read || (app.config.private_reads && api && req.path != "/api/health");
  if (!needs) return R::Unhandled;
  std::string given;
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) given = auth.substr(7);
  // EventSource cannot send headers, so the event stream alone takes ?token= as well.
  if (given.empty() && req.path == "/api/events") given = req.get_param_value("token");
  bool ok = false;
  for (const auto& t : app.config.tokens) ok |= constant_time_equal(given, t);
  if (ok) return R::Unhandled;
  res.set_header("WWW-Authenticate", "Bearer");
  if (has_body(req)) close_after(res);  // refused before its body was read
  fail(res, ErrorCode::unauthorized,
       given.empty()
           ? "this server needs 'Authorization: Bearer <token>' for " + req.method + " " + req.path
           : "the bearer token is not valid");
  return R::Handled;
}

void register_routes(httplib::Server& server, App& app) {
  for (const auto& r : routes()) {
    const std::string pattern = to_pattern(r.path);
    const Handler h = r.handler;
    auto wrapped = [&app, h](const httplib::Request& req, httplib::Response& res) {
      guarded(app, h, req, res);
    };
    const std::string m = r.method;
    if (m == "GET") {
      server.Get(pattern, wrapped);
    } else if (m == "POST") {
      // Read through a content reader, so the body cap counts decoded bytes (request_limits.cpp).
      server.Post(pattern, [&app, h](const httplib::Request& req, httplib::Response& res,
                                     const httplib::ContentReader& reader) {
        if (read_body(app, req, res, reader)) guarded(app, h, req, res);
      });
    } else if (m == "DELETE") {
      server.Delete(pattern, wrapped);
    }
  }
  // Everything else that is a GET: the dashboard's files (registered last, so /api wins).
  server.Get(R"(/.*)", [&app](const httplib::Request& req, httplib::Response& res) {
    guarded(app, get_static, req, res);
  });

  server.set_pre_routing_handler([&app](const httplib::Request& req, httplib::Response& res) {
    // Debian's cpp-httplib is built with brotli, which it applies at quality 11 to every text
    // and JSON response a browser accepts it for: 30-45 s for Plotly's 4.8 MB bundle, seconds
    // for a big /api/ecs. Responses go out uncompressed instead (a proxy in front of a shared
    // server may compress). The request object httplib hands us is its own non-const local, so
    // dropping the header here is well defined.
    auto& request = const_cast<httplib::Request&>(req);
    request.headers.erase("Accept-Encoding");
    if (!check_request(app, request, res)) return httplib::Server::HandlerResponse::Handled;
    return check_access(app, req, res);
  });
  // httplib calls this for every status >= 400, including ours: fill only empty bodies (its own
  // 404s for unknown routes, 413 for oversized bodies, 400 for unparsable requests).
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    // A body cut off at the raw-byte cap reaches httplib's own reader as a failed read (400).
    if (HttpServer::body_over_limit()) res.status = 413;
    if (!res.body.empty()) return;
    const ErrorCode code = code_for_status(res.status);
    std::string message;
    switch (code) {
      case ErrorCode::not_found:
        message = "no route for " + req.method + " " + req.path;
        break;
      case ErrorCode::payload_too_large:
        message = "request body too large";
        break;
      default:
        message = "HTTP error " + std::to_string(res.status);
        break;
    }
    res.set_content(error_body(code, message), "application/json");
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string message = "unknown error";
        try {
          if (ep) std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          message = e.what();
        } catch (...) {
        }
        fail(res, ErrorCode::internal, message);
      });
}

}  // namespace mpb::server

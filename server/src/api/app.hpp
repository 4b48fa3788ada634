#pragma once
// What every handler sees: the database, the queue, the event hub, caches and the config.
// Private to the server library; handlers are declared here and registered in routes.cpp.
// Eigen before httplib: httplib pulls in <resolv.h>, whose macro `_res` breaks Eigen's headers.
#include <Eigen/Dense>
// (keep this order)
#include <httplib.h>

#include <atomic>
#include <string>

#include <nlohmann/json.hpp>

#include "mpbench/db/database.hpp"
#include "mpbench/server/api_error.hpp"
#include "mpbench/server/config.hpp"
#include "mpbench/server/event_hub.hpp"
#include "mpbench/server/job_queue.hpp"
#include "mpbench/server/response_cache.hpp"

namespace mpb::server {

class HttpServer;
class StudyRunner;

struct App {
  ServerConfig config;
  db::Database& db;
  JobQueue& queue;
  StudyRunner& studies;
  EventHub& events;
  const HttpServer& http;
  ResponseCache cache;
  std::atomic<bool> stopping{false};
  // Finished experiments whose page answers the background warmer has made (answer_warmer.hpp).
  std::atomic<int64_t> experiments_warmed{0};
};

using Handler = void (*)(App&, const httplib::Request&, httplib::Response&);

// Helpers shared by handlers.
// A response body's JSON text; invalid UTF-8 (it may come from an uploaded file name) is
// replaced, not thrown.
std::string json_text(const nlohmann::json& body);
void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);
nlohmann::json parse_body(const httplib::Request& req);  // 400 on malformed JSON
int64_t path_id(const httplib::Request& req, size_t index = 1);
// Query parameters: absent -> fallback; malformed or out of range -> 400 naming the parameter.
int64_t query_int(const httplib::Request& req, const std::string& name, int64_t fallback,
                  int64_t min, int64_t max);
std::string query_str(const httplib::Request& req, const std::string& name);
// A finite number, or `fallback` when absent; 400 naming the parameter otherwise.
double query_number(const httplib::Request& req, const std::string& name, double fallback);

// An experiment's results version (db::experiment_results_version) for the caches of its
// aggregates, in one database read; 404 when there is no such experiment.
std::string experiment_version(App& app, int64_t id);

// A cached JSON answer with its version as ETag: a client that has it (If-None-Match) gets a
// 304 without a body, so a dashboard polling a finished experiment moves no bytes, and a
// running one's numbers come only when they changed. no-cache: always ask, never guess.
void send_versioned(const httplib::Request& req, httplib::Response& res, const std::string& version,
                    std::string body);

// GET /api/health's body: counters only, cheap enough for the poller thread.
std::string health_body(App& app);

// Handlers, one per route (routes.cpp holds the table).
void get_health(App&, const httplib::Request&, httplib::Response&);
void get_planners(App&, const httplib::Request&, httplib::Response&);
void get_openapi(App&, const httplib::Request&, httplib::Response&);
void list_maps(App&, const httplib::Request&, httplib::Response&);
void post_map(App&, const httplib::Request&, httplib::Response&);
void upload_map(App&, const httplib::Request&, httplib::Response&);
void get_map(App&, const httplib::Request&, httplib::Response&);
void get_map_voxels(App&, const httplib::Request&, httplib::Response&);
void post_experiment(App&, const httplib::Request&, httplib::Response&);
void list_experiments(App&, const httplib::Request&, httplib::Response&);
void get_experiment(App&, const httplib::Request&, httplib::Response&);
void cancel_experiment(App&, const httplib::Request&, httplib::Response&);
void delete_experiment(App&, const httplib::Request&, httplib::Response&);
void list_trials(App&, const httplib::Request&, httplib::Response&);
void get_summary(App&, const httplib::Request&, httplib::Response&);
void get_paper_comparison(App&, const httplib::Request&, httplib::Response&);
void get_results_csv(App&, const httplib::Request&, httplib::Response&);
void get_ompl_export(App&, const httplib::Request&, httplib::Response&);
void get_trial(App&, const httplib::Request&, httplib::Response&);
void get_ecs(App&, const httplib::Request&, httplib::Response&);
void get_recommendation(App&, const httplib::Request&, httplib::Response&);
void post_study(App&, const httplib::Request&, httplib::Response&);
void list_studies(App&, const httplib::Request&, httplib::Response&);
void get_study(App&, const httplib::Request&, httplib::Response&);
void cancel_study(App&, const httplib::Request&, httplib::Response&);
void delete_study(App&, const httplib::Request&, httplib::Response&);
void get_events(App&, const httplib::Request&, httplib::Response&);
void get_static(App&, const httplib::Request&, httplib::Response&);

// The route table (also the source of /api/openapi.json).
struct Route {
  const char* method;  // "GET", "POST", "DELETE"
  const char* path;    // OpenAPI style: /api/maps/{id}
  Handler handler;
  const char* summary;
  int success_status;
};
const std::vector<Route>& routes();
void register_routes(httplib::Server& server, App& app);
// Request limits, run before routing (request_limits.cpp): false = refused, `res` holds the
// error. Ranges (one, on static files only), body framing, Content-Length against the cap.
bool check_request(const App& app, httplib::Request& req, httplib::Response& res);
// The connection closes after this response ("Connection: close" tells the client so): for
// answers given without reading the request's body, which would otherwise read as the next request.
void close_after(httplib::Response& res);
bool has_body(const httplib::Request& req);
// Reads a POST body into req.body through httplib's decoding reader, capped at max_body_bytes
// of decoded bytes; false = refused (413/415/400 in `res`, the connection closes after it).
bool read_body(const App& app, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader& reader);
// Bearer-token check, run before routing (and before the body is read).
httplib::Server::HandlerResponse check_access(const App& app, const httplib::Request& req,
                                              httplib::Response& res);

}  // namespace mpb::server

// Health, planner descriptions, server-sent events and the dashboard's static files.
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "app.hpp"
#include "http_server.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/server/static_files.hpp"

namespace mpb::server {

std::string health_body(App& app) {
  // No file paths here: /api/health stays open under --private (for probes). No query either:
  // the poller thread answers it (server.cpp), from counters.
  const auto n = app.queue.counts();
  return nlohmann::json{{"status", "ok"},
                        {"version", "0.1.0"},
                        {"workers", app.queue.workers()},
                        {"busy_workers", n.busy},
                        {"planning_workers", app.queue.planning()},
                        {"queue", {{"queued", n.queued}, {"running", n.running}}},
                        {"connections", app.http.connections()},
                        {"requests", app.http.requests_in_flight()},
                        {"event_streams", app.events.streams()},
                        {"warmed_experiments", app.experiments_warmed.load()}}
      .dump();
}

void get_health(App& app, const httplib::Request&, httplib::Response& res) {
  res.set_content(health_body(app), "application/json");
}

namespace {

template <typename ParamsFn>
nlohmann::json describe(const std::vector<std::string>& names, ParamsFn params, const char* key) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& name : names) {
    auto specs = params(name);
    out.push_back(
        {{key, name}, {"params", specs ? describe_params(*specs) : nlohmann::json::array()}});
  }
  return out;
}

}  // namespace

void get_planners(App&, const httplib::Request&, httplib::Response& res) {
  send_json(res, {{"frontends", describe(known_frontend_names(), frontend_params, "name")},
                  {"backends", describe(known_backend_names(), backend_params, "name")},
                  {"generators", describe(generator_kinds(), generator_params, "kind")}});
}

void get_events(App& app, const httplib::Request&, httplib::Response& res) {
  if (app.events.full())
    throw ApiError(ErrorCode::unavailable,
                   "the server has " + std::to_string(app.events.streams()) +
                       " open event streams, its limit (--max-event-streams); retry later");
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  // httplib has written the response head when it first asks for content; the socket then goes
  // to the event hub's writer thread, and this request's thread is free again.
  res.set_chunked_content_provider("text/event-stream", [&app](size_t, httplib::DataSink&) {
    const int fd = HttpServer::take_socket();
    if (fd >= 0 && !app.events.adopt(fd)) {
      ::shutdown(fd, SHUT_RDWR);  // filled up meanwhile: the client's EventSource retries
      ::close(fd);
    }
    return false;  // nothing more for httplib to write
  });
}

void get_static(App& app, const httplib::Request& req, httplib::Response& res) {
  if (req.path.rfind("/api/", 0) == 0 || req.path == "/api")
    throw ApiError(ErrorCode::not_found, "no route for GET " + req.path);
  if (app.config.web_root.empty())
    throw ApiError(ErrorCode::not_found, "this server has no web root (start it with --web DIR)");
  auto file = resolve_static_path(app.config.web_root, req.path);
  if (!file) throw ApiError(ErrorCode::not_found, "no file " + req.path);
  std::ifstream in(*file, std::ios::binary);
  if (!in) throw ApiError(ErrorCode::not_found, "no file " + req.path);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  // The npm packages are fixed by the lockfile, so the browser may keep them (and V8 its
  // compiled code for Plotly, which halves the ECS page's load); our own modules change during
  // development, so the browser revalidates those.
  const bool vendored = req.path.rfind("/node_modules/", 0) == 0;
  res.set_header("Cache-Control", vendored ? "public, max-age=86400" : "no-cache");
  res.set_content(bytes.str(), mime_type(file->string()).c_str());
}

}  // namespace mpb::server

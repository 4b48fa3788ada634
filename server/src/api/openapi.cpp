// /api/openapi.json, generated from the route table, so the document lists exactly the routes
// the server registers, and the Trial schema generated from the trial record's field table.
// Other schemas stay prose (docs/api.md).
#include <regex>

#include "app.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb::server {

namespace {

// Query parameters per route path; the table in docs/api.md is the source.
nlohmann::json query_params(const std::string& method, const std::string& path) {
  auto q = [](const char* name, const char* type, const char* help) {
    return nlohmann::json{{"name", name},
                          {"in", "query"},
                          {"required", false},
                          {"description", help},
                          {"schema", {{"type", type}}}};
  };
  nlohmann::json out = nlohmann::json::array();
  if (method != "GET" && path != "/api/maps/upload") return out;
  if (path == "/api/maps") {
    out.push_back(q("limit", "integer", "page size, 1-10000 (100)"));
    out.push_back(q("offset", "integer", "rows to skip"));
    out.push_back(q("kind", "string", "maze, obstacle or real"));
    out.push_back(q("order", "string", "oldest (default) or newest first"));
  } else if (path == "/api/maps/upload") {
    out.push_back(q("format", "string", "pcd, ply or xyz"));
    out.push_back(q("crop", "string", "x0,y0,z0,x1,y1,z1 (m)"));
    out.push_back(q("resolution", "number", "planning grid, 0.02-1 m (0.1)"));
    out.push_back(q("name", "string", "a label"));
  } else if (path == "/api/experiments/{id}/trials" || path == "/api/experiments/{id}/summary" ||
             path == "/api/experiments/{id}/results.csv") {
    out.push_back(q("map_kind", "string", "only this map kind"));
    out.push_back(q("frontend", "string", "only this front-end"));
    out.push_back(q("backend", "string", "only this back-end"));
    if (path == "/api/experiments/{id}/trials") {
      out.push_back(q("success", "boolean", "only (un)successful trials"));
      out.push_back(q("map_id", "integer", "only trials on this map"));
      out.push_back(q("after", "integer", "only trials with a larger id"));
      out.push_back(q("limit", "integer", "page size, 1-10000 (100)"));
      out.push_back(q("offset", "integer", "rows to skip, 0-10000 (deeper: after=)"));
    }
  } else if (path == "/api/experiments/{id}/distributions" ||
             path == "/api/experiments/{id}/success-by-ecs") {
    out.push_back(q("map_kind", "string", "only this map kind"));
    out.push_back(q("frontend", "string", "only this front-end"));
    out.push_back(q("backend", "string", "only this back-end"));
    if (path == "/api/experiments/{id}/distributions")
      out.push_back(q("metric", "string", "a plot metric (total_ms)"));
    else
      out.push_back(q("bins", "integer", "bins per ECS component, 1-50 (8)"));
  } else if (path == "/api/experiments/{id}/paired") {
    out.push_back(q("a", "string", "first pair, frontend/backend"));
    out.push_back(q("b", "string", "second pair, frontend/backend"));
    out.push_back(q("metric", "string", "a plot metric (total_ms); lower is better"));
    out.push_back(q("map_kind", "string", "only this map kind"));
    out.push_back(q("tie", "number", "relative tie tolerance, 0-0.5 (0.01)"));
    out.push_back(q("points", "integer", "scatter points at most, 0-20000 (2000)"));
  } else if (path == "/api/ecs") {
    out.push_back(q("experiment_id", "integer", "count successes over this experiment only"));
    out.push_back(
        q("view", "string", "auto (points up to bin_above maps, else cells), points, bins"));
    out.push_back(
        q("bin_above", "integer", "view=auto: cells above this many maps, 0-20000 (5000)"));
    out.push_back(
        q("axes", "string", "cells: 2 or 3 of density,clutter,structure (density,clutter)"));
    out.push_back(q("bins", "string", "cells: bins per axis, each 1-64 (24,12; 3 axes: 12,8,8)"));
    out.push_back(q("after", "integer", "view=points: maps with a larger id (0)"));
    out.push_back(q("limit", "integer", "view=points: page size, 1-20000 (20000)"));
  } else if (path == "/api/recommend") {
    out.push_back(q("map_id", "integer", "rank pairs for this map's ECS"));
    out.push_back(q("density", "number", "or give the ECS: density"));
    out.push_back(q("clutter", "number", "ECS clutter"));
    out.push_back(q("structure", "number", "ECS structure"));
    out.push_back(q("k", "integer", "nearest maps to pool, 1-1000 (20)"));
    out.push_back(q("experiment_id", "integer", "only this experiment's trials"));
  } else if (path == "/api/events") {
    out.push_back(q("token", "string", "bearer token (EventSource cannot send headers)"));
  }
  return out;
}

// The API's Trial: the trial record (its field table generates the schema) plus where it is
// stored.
nlohmann::json trial_schema() {
  nlohmann::json s = trial_json_schema();
  s["properties"]["id"] = {{"type", "integer"}, {"description", "trial id"}};
  s["properties"]["experiment_id"] = {{"type", "integer"}};
  s["properties"]["map_id"] = {
      {"type", "integer"}, {"nullable", true}, {"description", "the maps row of its map"}};
  return s;
}

std::string content_type(const std::string& path) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) return "text/csv";
  if (path.find("/export/ompl") != std::string::npos) return "application/x-sqlite3";
  if (path == "/api/events") return "text/event-stream";
  return "application/json";
}

}  // namespace

void get_openapi(App& app, const httplib::Request&, httplib::Response& res) {
  nlohmann::json paths = nlohmann::json::object();
  const nlohmann::json error = {
      {"description", "error"},
      {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}};
  for (const auto& r : routes()) {
    std::string method = r.method;
    for (auto& ch : method) ch = static_cast<char>(std::tolower(ch));
    nlohmann::json op = {{"summary", r.summary},
                         {"operationId", std::string(r.method) + " " + r.path},
                         {"responses", nlohmann::json::object()}};
    nlohmann::json params = query_params(r.method, r.path);
    if (std::string(r.path).find("{id}") != std::string::npos)
      params.push_back(
          {{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "integer"}}}});
    if (!params.empty()) op["parameters"] = params;
    nlohmann::json ok = {{"description", "success"}};
    if (r.success_status != 204) ok["content"] = {{content_type(r.path), nlohmann::json::object()}};
    if (std::string(r.path) == "/api/trials/{id}")
      ok["content"]["application/json"]["schema"] = {{"$ref", "#/components/schemas/Trial"}};
    if (std::string(r.path) == "/api/experiments/{id}/trials")
      ok["content"]["application/json"]["schema"] = {
          {"type", "object"},
          {"properties",
           {{"trials", {{"type", "array"}, {"items", {{"$ref", "#/components/schemas/Trial"}}}}},
            {"total", {{"type", "integer"}}}}}};
    op["responses"][std::to_string(r.success_status)] = ok;
    op["responses"]["default"] = error;
    const bool write = std::string(r.method) != "GET";
    if (write || app.config.private_reads) op["security"] = {{{"bearer", nlohmann::json::array()}}};
    if (write && std::string(r.path) != "/api/maps/upload" && std::string(r.method) == "POST" &&
        std::string(r.path).find("cancel") == std::string::npos)
      op["requestBody"] = {{"required", true},
                           {"content", {{"application/json", nlohmann::json::object()}}}};
    if (std::string(r.path) == "/api/maps/upload")
      op["requestBody"] = {{"required", true},
                           {"content", {{"application/octet-stream", nlohmann::json::object()}}}};
    paths[r.path][method] = op;
  }
  nlohmann::json doc = {
      {"openapi", "3.0.3"},
      {"info",
       {{"title", "mpbench"},
        {"version", "0.1.0"},
        {"description",
         "Quadrotor motion-planner benchmark server; docs/api.md has the schemas."}}},
      {"paths", paths},
      {"components",
       {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}},
        {"schemas",
         {{"Trial", trial_schema()},
          {"Error",
           {{"type", "object"},
            {"properties",
             {{"error",
               {{"type", "object"},
                {"properties",
                 {{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}}}}}}}}}}}}}};
  send_json(res, doc);
}

}  // namespace mpb::server

// Maps: list, generate, upload a point cloud, get one, its voxels.
#include <cmath>
#include <cstdio>
#include <set>

#include "app.hpp"
#include "mpbench/core/number_list.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/stored_maps.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/point_cloud.hpp"
#include "mpbench/map/scan.hpp"

namespace mpb::server {

namespace {

constexpr double kEcsRadius = 0.2;  // m: the paper's robot radius, the ECS grid

// A stable content id for maps made through the API: FNV-1a 64 of what determines the voxels.
std::string content_uid(const std::string& kind, const std::string& what) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : kind + "|" + what) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return kind + "-api-" + buf;
}

double parse_resolution(double r) {
  if (!std::isfinite(r) || r < 0.02 || r > 1.0)
    throw ApiError(ErrorCode::unprocessable,
                   "resolution must be in [0.02, 1] m, got " + std::to_string(r));
  return r;
}

// Rasterises, computes the ECS and stores the map; returns its row. Both grids (the map's at
// `resolution` and the ECS grid at 0.2 m) are admitted before either is allocated.
db::MapRow store_environment(App& app, const Environment& env, double resolution,
                             const std::string& uid, const std::string& name, std::string cloud,
                             const std::string& cloud_format) {
  if (auto s =
          admit_map("map", env.origin, env.size, {resolution, kEcsRadius, 0.0}, app.config.limits);
      !s)
    throw ApiError(ErrorCode::unprocessable, s.error().message);
  const VoxelMap planning = env.rasterize(resolution);
  const Ecs ecs = compute_ecs(env.rasterize(kEcsRadius));
  db::MapRow row;
  row.uid = uid;
  row.name = name;
  row.kind = env.record.kind;
  row.params = env.record.params;
  row.seed = static_cast<int64_t>(env.record.seed);
  for (int k = 0; k < 3; ++k) {
    row.origin[k] = planning.origin()[k];
    row.size[k] = planning.size()[k];
    row.dims[k] = planning.dims()[k];
  }
  row.resolution = resolution;
  row.encoding = "mpmap";
  row.data = encode_mpmap(planning);
  row.cloud = std::move(cloud);
  row.cloud_format = cloud_format;
  row.ecs = db::EcsRow{ecs.density,
                       ecs.clutter,
                       ecs.structure,
                       ecs.radius,
                       static_cast<int64_t>(ecs.cells),
                       static_cast<int64_t>(ecs.occupied)};
  app.db.write([&](db::Connection& c) { db::upsert_map(c, row); });
  return *app.db.read([&](db::Connection& c) { return db::get_map(c, row.id); });
}

const std::set<std::string> kMapKeys = {"kind", "seed", "params", "resolution", "name"};

}  // namespace

void list_maps(App& app, const httplib::Request& req, httplib::Response& res) {
  db::MapFilter f;
  f.kind = query_str(req, "kind");
  f.limit = query_int(req, "limit", 100, 1, 10000);
  f.offset = query_int(req, "offset", 0, 0, INT64_MAX);
  const std::string order = query_str(req, "order");
  if (order != "" && order != "oldest" && order != "newest")
    throw ApiError(ErrorCode::bad_request, "order must be oldest or newest, got '" + order + "'");
  f.newest_first = order == "newest";
  nlohmann::json maps = nlohmann::json::array();
  int64_t total = 0;
  app.db.read([&](db::Connection& c) {
    for (const auto& m : db::list_maps(c, f)) maps.push_back(db::map_to_json(m));
    total = db::count_maps(c, f.kind);
  });
  send_json(res, {{"maps", std::move(maps)}, {"total", total}});
}

void post_map(App& app, const httplib::Request& req, httplib::Response& res) {
  const auto body = parse_body(req);
  if (!body.is_object()) throw ApiError(ErrorCode::bad_request, "the body must be a JSON object");
  for (const auto& [key, value] : body.items())
    if (!kMapKeys.count(key))
      throw ApiError(ErrorCode::unprocessable,
                     "unknown key '" + key + "' (known: kind, seed, params, resolution, name)");
  if (!body.contains("kind") || !body["kind"].is_string())
    throw ApiError(ErrorCode::unprocessable, "'kind' must be a string (maze or obstacle)");
  const std::string kind = body["kind"];
  uint64_t seed = 1;
  if (body.contains("seed")) {
    const auto& s = body["seed"];
    if (!s.is_number_integer() || s.get<int64_t>() < 0 || s.get<uint64_t>() > kMaxSeed)
      throw ApiError(ErrorCode::unprocessable, "'seed' must be an integer in [0, 2^53 - 1]");
    seed = s.get<uint64_t>();
  }
  const nlohmann::json params = body.value("params", nlohmann::json::object());
  if (!params.is_object()) throw ApiError(ErrorCode::unprocessable, "'params' must be an object");
  double resolution = 0.1;
  if (body.contains("resolution")) {
    if (!body["resolution"].is_number())
      throw ApiError(ErrorCode::unprocessable, "'resolution' must be a number");
    resolution = parse_resolution(body["resolution"].get<double>());
  }
  std::string name;
  if (body.contains("name")) {
    if (!body["name"].is_string() || body["name"].get<std::string>().size() > 200)
      throw ApiError(ErrorCode::unprocessable, "'name' must be a string of at most 200 chars");
    name = body["name"];
  }
  auto env = generate_environment(kind, params, seed);
  if (!env) throw ApiError(ErrorCode::unprocessable, env.error().message);
  char res_text[32];
  std::snprintf(res_text, sizeof res_text, "%.6g", resolution);
  const std::string uid =
      content_uid(kind, env->record.params.dump() + "|" + std::to_string(seed) + "|" + res_text);
  auto row = store_environment(app, *env, resolution, uid, name, "", "");
  send_json(res, db::map_to_json(row), 201);
}

void upload_map(App& app, const httplib::Request& req, httplib::Response& res) {
  if (req.body.empty()) throw ApiError(ErrorCode::bad_request, "the body must hold the cloud file");
  std::string format = query_str(req, "format");
  if (format.empty()) format = "pcd";
  if (format == "laz")
    throw ApiError(ErrorCode::unprocessable,
                   "LAZ (LASzip-compressed LAS) is not supported; decompress it to .las first");
  if (!is_scan_format(format))
    throw ApiError(ErrorCode::bad_request,
                   "format must be pcd, ply, xyz, las, bt or ot, got '" + format + "'");
  std::optional<Eigen::AlignedBox3d> crop;
  if (req.has_param("crop")) {
    const std::string text = req.get_param_value("crop");
    const auto parsed = parse_number_list(text);
    if (!parsed)
      throw ApiError(ErrorCode::bad_request, "crop must be x0,y0,z0,x1,y1,z1, got '" + text + "'");
    const std::vector<double>& v = *parsed;
    if (v.size() != 6)
      throw ApiError(ErrorCode::bad_request, "crop must be six numbers x0,y0,z0,x1,y1,z1");
    crop =
        Eigen::AlignedBox3d(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]));
  }
  double resolution = 0.1;
  if (req.has_param("resolution")) {
    const std::string s = req.get_param_value("resolution");
    const auto parsed = parse_number(s);
    if (!parsed)
      throw ApiError(ErrorCode::bad_request, "resolution must be a number, got '" + s + "'");
    resolution = parse_resolution(*parsed);
  }
  const std::string name = query_str(req, "name");
  if (name.size() > 200) throw ApiError(ErrorCode::bad_request, "name is longer than 200 chars");
  ScanOptions scan_options;
  scan_options.limits = app.config.limits;
  auto scan = read_scan(req.body, format, name.empty() ? "upload." + format : name, scan_options);
  if (!scan) throw ApiError(ErrorCode::unprocessable, scan.error().message);
  auto env = environment_from_scan(*scan, crop, resolution);
  if (!env) throw ApiError(ErrorCode::unprocessable, env.error().message);
  char res_text[32];
  std::snprintf(res_text, sizeof res_text, "%.6g", resolution);
  const std::string uid = content_uid("real", std::to_string(std::hash<std::string>{}(req.body)) +
                                                  "|" + std::to_string(req.body.size()) + "|" +
                                                  env->record.params.dump() + "|" + res_text);
  auto row = store_environment(app, *env, resolution, uid, name, req.body, format);
  send_json(res, db::map_to_json(row), 201);
}

void get_map(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  auto m = app.db.read([&](db::Connection& c) { return db::get_map(c, id); });
  if (!m) throw ApiError(ErrorCode::not_found, "no map " + std::to_string(id));
  send_json(res, db::map_to_json(*m));
}

void get_map_voxels(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  // Stored voxels, or a generated map imported from result lines regenerated from its record.
  auto m = db::map_with_voxels(app.db, id);
  if (!m) throw ApiError(ErrorCode::not_found, m.error().message);
  const std::string body = app.cache.get("voxels:" + std::to_string(id), m->created, [&] {
    auto grid = decode_mpmap(m->data, app.config.limits);
    if (!grid)
      throw ApiError(ErrorCode::internal, "stored map is corrupt: " + grid.error().message);
    std::string out = "{\"origin\":[";
    char buf[160];
    for (int k = 0; k < 3; ++k) {
      std::snprintf(buf, sizeof buf, "%s%.17g", k ? "," : "", grid->origin()[k]);
      out += buf;
    }
    std::snprintf(buf, sizeof buf, "],\"resolution\":%.17g,\"dims\":[%d,%d,%d],\"occupied\":[",
                  grid->resolution(), grid->dims().x(), grid->dims().y(), grid->dims().z());
    out += buf;
    // Written by hand: a million-cell map would otherwise build a million json nodes.
    bool first = true;
    const auto& occ = grid->occupancy();
    for (size_t k = 0; k < occ.size(); ++k)
      if (occ[k]) {
        if (!first) out += ',';
        out += std::to_string(k);
        first = false;
      }
    return out + "]}";
  });
  res.set_content(body, "application/json");
}

}  // namespace mpb::server

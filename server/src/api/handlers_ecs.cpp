// GET /api/ecs: the ECS scatter, as one point per map or binned on a grid (docs/api.md, "ECS
// scatter"). A dashboard over 20,000 maps gets a few hundred cells instead of every map.
#include <algorithm>
#include <charconv>
#include <string_view>

#include "app.hpp"
#include "experiment_cache.hpp"
#include "mpbench/db/ecs_bins.hpp"
#include "mpbench/db/ecs_scatter.hpp"

namespace mpb::server {
namespace {

constexpr int64_t kMaxPointsPage = 20000;  // maps per points answer (~3 MB of JSON)
constexpr int64_t kDefaultBinAbove = 5000;
constexpr int kMaxBins = 64;

std::vector<std::string_view> comma_list(std::string_view s) {
  std::vector<std::string_view> out;
  for (size_t start = 0;;) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

[[noreturn]] void refuse_ecs_query(const std::string& message) {
  throw ApiError(ErrorCode::bad_request, message);
}

db::EcsGrid grid_of(const httplib::Request& req) {
  std::vector<db::EcsComponent> axes;
  if (req.has_param("axes")) {
    const std::string text = req.get_param_value("axes");
    for (const std::string_view name : comma_list(text)) {
      const auto c = db::parse_ecs_component(name);
      if (!c)
        refuse_ecs_query("axes: unknown ECS component '" + std::string(name) +
                         "' (density, clutter, structure)");
      if (std::find(axes.begin(), axes.end(), *c) != axes.end())
        refuse_ecs_query("axes: '" + std::string(name) + "' twice");
      axes.push_back(*c);
    }
    if (axes.size() != 2 && axes.size() != 3)
      refuse_ecs_query("axes: two or three of density, clutter, structure, comma-separated");
  }
  db::EcsGrid grid = db::default_ecs_grid(axes.empty() ? 2 : axes.size());
  if (!axes.empty()) grid.axes = axes;
  if (req.has_param("bins")) {
    const std::string text = req.get_param_value("bins");
    const auto parts = comma_list(text);
    if (parts.size() != grid.axes.size())
      refuse_ecs_query("bins: one count per axis (" + std::to_string(grid.axes.size()) +
                       "), got '" + text + "'");
    for (size_t a = 0; a < parts.size(); ++a) {
      int n = 0;
      const auto [end, ec] = std::from_chars(parts[a].data(), parts[a].data() + parts[a].size(), n);
      if (ec != std::errc() || end != parts[a].data() + parts[a].size() || n < 1 || n > kMaxBins)
        refuse_ecs_query("bins: each 1-" + std::to_string(kMaxBins) + ", got '" +
                         std::string(parts[a]) + "'");
      grid.bins[a] = n;
    }
  }
  return grid;
}

std::string grid_key(const db::EcsGrid& g) {
  std::string key;
  for (size_t a = 0; a < g.axes.size(); ++a)
    key += std::string(db::ecs_component_name(g.axes[a])) + "=" + std::to_string(g.bins[a]) + ",";
  return key;
}

nlohmann::json points_json(const db::EcsPointPage& page) {
  nlohmann::json maps = nlohmann::json::array();
  for (const auto& p : page.maps) maps.push_back(db::to_json(p));
  return {{"binned", false},
          {"maps", std::move(maps)},
          {"next_after", page.next_after ? nlohmann::json(*page.next_after) : nlohmann::json()}};
}

}  // namespace

void get_ecs(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = query_int(req, "experiment_id", 0, 0, INT64_MAX);
  // One experiment's scatter changes with its own trials and the maps, not with other jobs.
  const std::string maps = app.db.read([](db::Connection& c) { return db::maps_version(c); });
  const std::string results =
      id == 0 ? app.db.read([](db::Connection& c) { return db::results_version(c); })
              : experiment_version(app, id);
  const std::string view = req.has_param("view") ? req.get_param_value("view") : "auto";
  if (view != "auto" && view != "points" && view != "bins")
    refuse_ecs_query("view: auto, points or bins, got '" + view + "'");
  std::string key = "ecs:" + std::to_string(id) + ":" + view + ":";
  std::function<nlohmann::json(db::Connection&)> compute;
  if (view == "points") {
    if (req.has_param("axes") || req.has_param("bins") || req.has_param("bin_above"))
      refuse_ecs_query("axes, bins and bin_above shape binned answers: not with view=points");
    const int64_t after = query_int(req, "after", 0, 0, INT64_MAX);
    const int64_t limit = query_int(req, "limit", kMaxPointsPage, 1, kMaxPointsPage);
    key += std::to_string(after) + ":" + std::to_string(limit);
    compute = [=](db::Connection& c) { return points_json(db::ecs_points(c, id, after, limit)); };
  } else {
    if (req.has_param("after") || req.has_param("limit"))
      refuse_ecs_query("after and limit page the points: use view=points");
    const db::EcsGrid grid = grid_of(req);
    const int64_t bin_above =
        view == "bins" ? -1 : query_int(req, "bin_above", kDefaultBinAbove, 0, kMaxPointsPage);
    key += grid_key(grid) + ":" + std::to_string(bin_above);
    compute = [=](db::Connection& c) {
      const db::EcsPointPage all = db::ecs_points(c, id);
      if (static_cast<int64_t>(all.maps.size()) <= bin_above) return points_json(all);
      return db::bin_ecs_points(all.maps, grid);
    };
  }
  key += ":maps=" + maps;
  const auto body_of = [&] {
    return json_text(app.db.read([&](db::Connection& c) { return compute(c); }));
  };
  // The dashboard's own answers of an experiment (the default grids of both views) are kept in
  // the database too (experiment_cache.hpp), so a fresh server does not read its trials again;
  // pages of points and other grids only in memory, so they cannot crowd the stored summaries.
  const bool dashboards =
      id != 0 && view != "points" && !req.has_param("bins") && !req.has_param("bin_above");
  std::string body = dashboards ? experiment_answer(app, id, key, results, body_of)
                                : app.cache.get(key, results, body_of);
  send_versioned(req, res, results + "/" + maps, std::move(body));
}

}  // namespace mpb::server

#include "mpbench/map/scan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mpbench/core/ascii.hpp"
#include "mpbench/core/hash.hpp"
#include "mpbench/map/las.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/octomap_file.hpp"
#include "mpbench/map/point_cloud.hpp"

namespace mpb {
namespace {

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

nlohmann::json box_json(const Eigen::AlignedBox3d& b) {
  return {b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()};
}

Result<Scan> read_octree(std::string_view bytes, const std::string& format,
                         const ScanOptions& options, Scan scan) {
  auto tree = read_octomap(bytes, format,
                           {.max_leaves = options.limits.max_cloud_points,
                            .min_resolution = options.limits.min_resolution});
  if (!tree) return tree.error();
  if (tree->boxes.occupied.empty()) return invalid_argument("the octree has no occupied leaves");
  tree->boxes.unknown_is_occupied = options.unknown_is_occupied;
  scan.bounds = tree->bounds;
  const double all = scan.bounds.volume();
  scan.info = {{"tree", tree->tree_type},
               {"octree_resolution", tree->resolution},
               {"occupied_leaves", tree->boxes.occupied.size()},
               {"free_leaves", tree->boxes.known_free.size()},
               {"occupied_m3", tree->occupied_m3},
               {"free_m3", tree->free_m3},
               {"unknown_m3", std::max(0.0, all - tree->occupied_m3 - tree->free_m3)},
               {"unknown", options.unknown_is_occupied ? "occupied" : "free"}};
  if (!options.unknown_is_occupied) tree->boxes.known_free.clear();  // not consulted: not kept
  scan.geometry = std::move(tree->boxes);
  return scan;
}

// An identity for what shapes the geometry: the bytes and the options that filter them.
std::string scan_id(std::string_view bytes, const std::string& format, const ScanOptions& o) {
  std::string opts = format;
  for (int c : o.drop_classes) opts.append(",").append(std::to_string(c));
  if (o.unknown_is_occupied) opts.append(",unknown-occupied");
  return hex16(fnv1a64(opts, fnv1a64(bytes)));
}

}  // namespace

bool is_scan_format(const std::string& format) {
  for (const char* f : {"pcd", "ply", "xyz", "las", "bt", "ot"})
    if (format == f) return true;
  return false;
}

Result<std::string> scan_format_from_path(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : ascii_lower(path.substr(dot + 1));
  if (ext == "bt" || ext == "ot") return ext;
  auto cloud = cloud_format_from_path(path);
  if (!cloud) {
    if (ext == "laz") return cloud.error();
    return invalid_argument("'" + path +
                            "': unknown scan extension (use .pcd, .ply, .xyz, .las, .bt or .ot)");
  }
  return cloud;
}

Result<Scan> read_scan(std::string_view bytes, const std::string& format_in,
                       const std::string& name, const ScanOptions& options) {
  const std::string format = ascii_lower(format_in);
  if (!is_scan_format(format))
    return invalid_argument("unknown scan format '" + format_in +
                            "' (known: pcd, ply, xyz, las, bt, ot)");
  if (!options.drop_classes.empty() && format != "las")
    return invalid_argument("a classification filter applies to LAS files only, not ." + format);
  Scan scan;
  scan.name = name;
  scan.format = format;
  scan.content_id = scan_id(bytes, format, options);
  if (format == "bt" || format == "ot") return read_octree(bytes, format, options, std::move(scan));

  std::vector<Eigen::Vector3d> points;
  if (format == "las") {
    auto las = read_las(bytes, {.drop_classes = options.drop_classes,
                                .max_points = options.limits.max_cloud_points});
    if (!las) return las.error();
    scan.info = {{"las_version", std::to_string(las->header.version_major) + "." +
                                     std::to_string(las->header.version_minor)},
                 {"point_format", las->header.point_format},
                 {"dropped_points", las->dropped},
                 {"drop_classes", options.drop_classes}};
    points = std::move(las->points);
  } else {
    auto read = read_cloud_bytes(bytes, format, options.limits);
    if (!read) return read.error();
    points = std::move(*read);
  }
  if (points.empty()) return invalid_argument("the point cloud is empty (no finite points)");
  for (const auto& p : points) scan.bounds.extend(p);
  scan.info["points"] = points.size();
  scan.geometry = PointSet{std::move(points)};
  return scan;
}

Result<Scan> read_scan_file(const std::string& path, const ScanOptions& options) {
  auto format = scan_format_from_path(path);
  if (!format) return format.error();
  auto bytes = read_file_bytes(path, options.limits.max_file_bytes);
  if (!bytes) return bytes.error();
  auto scan = read_scan(*bytes, *format, base_name(path), options);
  if (!scan) return Error{scan.error().code, path + ": " + scan.error().message};
  return scan;
}

Result<Environment> environment_from_scan(const Scan& scan,
                                          const std::optional<Eigen::AlignedBox3d>& crop,
                                          double resolution) {
  nlohmann::json params = scan.info;
  params["source"] = scan.name;
  params["format"] = scan.format;
  params["source_id"] = scan.content_id;
  if (const auto* cloud = std::get_if<PointSet>(&scan.geometry))
    return environment_from_points(cloud->points, crop, resolution, std::move(params));

  const auto& boxes = std::get<BoxSet>(scan.geometry);
  Eigen::AlignedBox3d box = scan.bounds;
  if (crop) {
    if (!crop->min().allFinite() || !crop->max().allFinite() ||
        (crop->min().array() >= crop->max().array()).any())
      return invalid_argument("crop box must have min < max on every axis");
    box = *crop;
  }
  Environment env;
  env.record.kind = "real";
  env.origin = box.min();
  env.size = box.sizes().cwiseMax(Eigen::Vector3d::Constant(resolution));
  BoxSet inside = boxes_within(boxes, Eigen::AlignedBox3d(env.origin, env.origin + env.size));
  if (inside.occupied.empty()) {
    std::ostringstream m;
    m << "crop box [" << box.min().transpose() << "] - [" << box.max().transpose()
      << "] contains none of the octree's " << boxes.occupied.size() << " occupied leaves";
    return invalid_argument(m.str());
  }
  params["occupied_leaves"] = inside.occupied.size();
  params["crop"] = crop ? box_json(*crop) : nlohmann::json(nullptr);
  env.record.params = std::move(params);
  env.source = std::move(inside);
  return env;
}

}  // namespace mpb

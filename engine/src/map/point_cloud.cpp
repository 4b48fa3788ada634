#include "mpbench/map/point_cloud.hpp"

#include <cmath>
#include <sstream>

#include "cloud_readers.hpp"
#include "mpbench/core/ascii.hpp"
#include "mpbench/map/las.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb {

Result<std::vector<Eigen::Vector3d>> read_cloud_bytes(std::string_view bytes,
                                                      const std::string& format,
                                                      const AdmissionLimits& limits) {
  const std::string f = ascii_lower(format);
  if (f == "pcd") return cloud::read_pcd(bytes, limits);
  if (f == "ply") return cloud::read_ply(bytes, limits);
  if (f == "xyz") return cloud::read_xyz(bytes, limits);
  if (f == "las") {
    LasReadOptions options;
    options.max_points = limits.max_cloud_points;
    auto las = read_las(bytes, options);
    if (!las) return las.error();
    return std::move(las->points);
  }
  return invalid_argument("unknown cloud format '" + format + "' (known: pcd, ply, xyz, las)");
}

Result<std::string> cloud_format_from_path(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : ascii_lower(path.substr(dot + 1));
  if (ext == "pcd" || ext == "ply" || ext == "xyz" || ext == "las") return ext;
  if (ext == "laz")
    return invalid_argument("'" + path +
                            "': LAZ (LASzip-compressed LAS) is not supported; decompress it to "
                            ".las first");
  return invalid_argument("'" + path +
                          "': unknown point-cloud extension (use .pcd, .ply, .xyz or .las)");
}

Result<Environment> environment_from_points(std::vector<Eigen::Vector3d> points,
                                            const std::optional<Eigen::AlignedBox3d>& crop,
                                            double resolution, nlohmann::json source_params) {
  if (points.empty()) return invalid_argument("the point cloud is empty (no finite points)");
  if (!(resolution > 0) || !std::isfinite(resolution))
    return invalid_argument("resolution must be positive and finite");
  const size_t total = points.size();
  Environment env;
  if (crop) {
    if (!crop->min().allFinite() || !crop->max().allFinite() ||
        (crop->min().array() >= crop->max().array()).any())
      return invalid_argument("crop box must have min < max on every axis");
    std::erase_if(points, [&](const Eigen::Vector3d& p) { return !crop->contains(p); });
    if (points.empty()) {
      std::ostringstream m;
      m << "crop box [" << crop->min().transpose() << "] - [" << crop->max().transpose()
        << "] contains none of the " << total << " points";
      return invalid_argument(m.str());
    }
    env.origin = crop->min();
    env.size = crop->sizes();
  } else {
    Eigen::AlignedBox3d box;
    for (const auto& p : points) box.extend(p);
    // round(extent / res) + 1 cells: the margin either side is between 1/4 and 3/4 of a cell.
    const Eigen::Vector3d cells = (box.sizes() / resolution).array().round() + 1;
    env.size = cells * resolution;
    env.origin = box.center() - env.size / 2;
  }
  env.record.kind = "real";
  env.record.params = std::move(source_params);
  if (!env.record.params.is_object()) env.record.params = nlohmann::json::object();
  env.record.params["points"] = points.size();
  env.record.params["crop"] =
      crop ? nlohmann::json{crop->min().x(), crop->min().y(), crop->min().z(),
                            crop->max().x(), crop->max().y(), crop->max().z()}
           : nlohmann::json(nullptr);
  env.source = PointSet{std::move(points)};
  return env;
}

Result<Environment> environment_from_cloud_file(const std::string& path,
                                                const std::optional<Eigen::AlignedBox3d>& crop,
                                                double resolution, const AdmissionLimits& limits) {
  auto format = cloud_format_from_path(path);
  if (!format) return format.error();
  auto bytes = read_file_bytes(path, limits.max_file_bytes);
  if (!bytes) return bytes.error();
  auto points = read_cloud_bytes(*bytes, *format, limits);
  if (!points) return Error{points.error().code, path + ": " + points.error().message};
  const size_t slash = path.find_last_of('/');
  auto env = environment_from_points(
      std::move(*points), crop, resolution,
      {{"source", path.substr(slash == std::string::npos ? 0 : slash + 1)}});
  if (!env) return Error{env.error().code, path + ": " + env.error().message};
  return env;
}

Result<Environment> environment_from_cloud_bytes(std::string_view bytes, const std::string& format,
                                                 const std::optional<Eigen::AlignedBox3d>& crop,
                                                 double resolution, const AdmissionLimits& limits) {
  auto points = read_cloud_bytes(bytes, format, limits);
  if (!points) return points.error();
  return environment_from_points(std::move(*points), crop, resolution,
                                 {{"source", "upload." + ascii_lower(format)}});
}

}  // namespace mpb

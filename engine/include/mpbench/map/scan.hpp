#pragma once
// A real scan, whatever its file format: the points of a PCD, PLY, XYZ or LAS cloud, or the
// leaves of an OctoMap octree (.bt, .ot), in the scan's own frame, with what the file said
// about itself. Real maps are cut from scans: one crop (`environment_from_scan`) or a
// deterministic set of crops (real_crops.hpp).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/map/box_set.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {

struct ScanOptions {
  // LAS only: ASPRS classes left out (2 ground, 7 low noise, 18 high noise, ...).
  std::vector<int> drop_classes;
  // OctoMap only: treat space the octree has no node for as occupied (a conservative planner);
  // by default it is free, as the paper treats the space between a cloud's points.
  bool unknown_is_occupied = false;
  // Points or octree leaves (max_cloud_points), file bytes, octree resolution: refused beyond.
  AdmissionLimits limits;
};

struct Scan {
  std::string name;        // file name without directories ("upload.las" for uploads)
  std::string format;      // pcd, ply, xyz, las, bt, ot
  std::string content_id;  // 16 hex digits over the file's bytes and the options that shape it
  std::variant<PointSet, BoxSet> geometry;  // in the scan's frame
  Eigen::AlignedBox3d bounds;               // of every point, or every octree leaf
  // What the file said: {"points"} or {"occupied_leaves","free_leaves","octree_resolution",
  // "occupied_m3","free_m3","unknown_m3" (of the bounds)}, LAS version / point format, etc.
  nlohmann::json info = nlohmann::json::object();
};

// Formats by extension, case-insensitive: pcd, ply, xyz, las, bt, ot. A .laz file is refused
// with its name (LASzip-compressed); anything else lists what is known.
Result<std::string> scan_format_from_path(const std::string& path);
bool is_scan_format(const std::string& format);

Result<Scan> read_scan(std::string_view bytes, const std::string& format, const std::string& name,
                       const ScanOptions& options = {});
// Errors carry the path.
Result<Scan> read_scan_file(const std::string& path, const ScanOptions& options = {});

// The scan cut to `crop` (scan frame; the whole scan without one) as an Environment of kind
// "real" meant to be rasterised at `resolution`; record.params = {"source", "format", "crop"}
// and the scan's info. A point cloud's box follows environment_from_points (without a crop, the
// cloud centred in round(extent / res) + 1 cells). An octree's box is the crop or the mapped
// bounds from their minimum, an axis thinner than `resolution` widened to one cell. A crop
// holding nothing of the scan is an error.
Result<Environment> environment_from_scan(const Scan& scan,
                                          const std::optional<Eigen::AlignedBox3d>& crop,
                                          double resolution = 0.1);

}  // namespace mpb

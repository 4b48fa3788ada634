#pragma once
// Real maps (paper, section III-A): a point cloud cropped to a box and voxelised. Readers:
// PCD (ascii, binary, binary_compressed; through PCL), PLY (ascii and binary, float or double
// coordinates; our own reader, since PCL's rejects doubles) and XYZ text ("x y z" per line,
// extra columns ignored, '#' comments). Points with a non-finite coordinate are skipped.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/core/result.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {

// The points of a cloud in double precision; "pcd", "ply" or "xyz".
Result<std::vector<Eigen::Vector3d>> read_cloud_bytes(std::string_view bytes,
                                                      const std::string& format);
// The format from the file name's extension (case-insensitive), or an error.
Result<std::string> cloud_format_from_path(const std::string& path);

// An Environment of kind "real". Its box is the crop box, or the cloud's bounding box; a box
// thinner than `min_extent` along an axis (a flat cloud) is widened to it, so each axis gets at
// least one cell. Empty clouds and crop boxes holding no point are errors.
Result<Environment> environment_from_points(std::vector<Eigen::Vector3d> points,
                                            const std::optional<Eigen::AlignedBox3d>& crop,
                                            double min_extent, nlohmann::json source_params);

// `resolution_hint` (m) is the smallest box extent per axis; see environment_from_points.
Result<Environment> environment_from_cloud_file(const std::string& path,
                                                const std::optional<Eigen::AlignedBox3d>& crop,
                                                double resolution_hint = 0.1);
Result<Environment> environment_from_cloud_bytes(std::string_view bytes, const std::string& format,
                                                 const std::optional<Eigen::AlignedBox3d>& crop);

}  // namespace mpb

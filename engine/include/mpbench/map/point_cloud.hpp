#pragma once
// Real maps (paper, section III-A): a point cloud cropped to a box and voxelised. Readers (our
// own, each trusting no header: counts are checked against the bytes present and the admission
// limits before anything is allocated): PCD (ascii, binary, binary_compressed; any numeric x/y/z
// type), PLY (ascii and binary, float, double or integer coordinates) and XYZ text ("x y z" per
// line, extra columns ignored, '#' comments); LAS through read_las (las.hpp). Points with a
// non-finite coordinate are skipped.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {

// The points of a cloud in double precision; "pcd", "ply", "xyz" or "las". More points than
// limits.max_cloud_points (claimed or read) is an error with code "limit_exceeded".
Result<std::vector<Eigen::Vector3d>> read_cloud_bytes(std::string_view bytes,
                                                      const std::string& format,
                                                      const AdmissionLimits& limits = {});
// The format from the file name's extension (case-insensitive), or an error.
Result<std::string> cloud_format_from_path(const std::string& path);

// An Environment of kind "real" whose grid is meant to be rasterised at `resolution`.
// With a crop box, the box is the crop box (origin = its minimum, dims = ceil(extent / res)).
// Without one, the cloud's bounding box is centred in a grid of round(extent / res) + 1 cells per
// axis, so every point lies at least a quarter of a cell inside the box and none on a cell
// boundary: a cloud of cell centres (an exported map) comes back cell for cell. Empty clouds and
// crop boxes holding no point are errors.
Result<Environment> environment_from_points(std::vector<Eigen::Vector3d> points,
                                            const std::optional<Eigen::AlignedBox3d>& crop,
                                            double resolution, nlohmann::json source_params);

Result<Environment> environment_from_cloud_file(const std::string& path,
                                                const std::optional<Eigen::AlignedBox3d>& crop,
                                                double resolution = 0.1,
                                                const AdmissionLimits& limits = {});
Result<Environment> environment_from_cloud_bytes(std::string_view bytes, const std::string& format,
                                                 const std::optional<Eigen::AlignedBox3d>& crop,
                                                 double resolution = 0.1,
                                                 const AdmissionLimits& limits = {});

}  // namespace mpb

#pragma once
// Real maps as the paper makes them (section V-A: "600 real maps ... cropped from STPLS3D and
// M3ED", 20 x 10 x 5 m): crops of one scan, drawn deterministically from a seed. A crop is a box
// of `size` at a random position inside the scan's bounds, optionally turned by a random yaw
// about z; the map is the scan seen from the crop's own frame (origin at the crop's corner,
// like a generated map). A crop is kept only when it is
//   non-trivial: ECS density (occupied share at the robot radius) >= min_density, and
//   feasible: problem sampling finds a start-goal pair on the inflated planning grid, the same
//             filter every generated map's problems pass (problems.hpp);
// otherwise the next draw of the same stream is tried, up to max_attempts. So member k of a set
// depends on (seed, k) alone, and its record (crop pose + attempt) regenerates it.
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/scan.hpp"

namespace mpb {

struct CropPose {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // in the scan's frame
  double yaw = 0;                                    // rad about z
  Eigen::Vector3d size{20, 10, 5};                   // m
};

struct CropFilter {
  double min_density = 0.01;  // ECS density at the robot radius; the paper's real maps: ~0.07
  double robot_radius = 0.2;  // m: the ECS grid
  double resolution = 0.1;    // m: planning grid
  double inflation = 0.3;     // m
  double min_problem_distance = 14;  // m between start and goal
};

struct CropSetOptions {
  Eigen::Vector3d size{20, 10, 5};
  bool yaw = false;  // draw a yaw in [0, 2 pi) per crop
  CropFilter filter;
  int max_attempts = 200;  // draws per member before it is given up
};

// The scan inside the crop, in the crop's frame ([0, size] from the origin 0). record.params:
// {"source", "format", "source_id", "crop": {"centre", "yaw", "size"}, ...}.
Result<Environment> crop_environment(const Scan& scan, const CropPose& pose);

// The pose of a record made by crop_environment / pick_crop (its params["crop"]).
Result<CropPose> crop_pose_from_json(const nlohmann::json& crop);
nlohmann::json to_json(const CropPose& pose);

struct CropPick {
  CropPose pose;
  int attempt = 0;  // 0-based draw that was kept
  Environment environment;
  Ecs ecs;
};

// Member `member` of the set drawn with `seed`. An error when the crop does not fit in the
// scan's bounds, or when no draw passes the filter (the message says why the last one failed).
Result<CropPick> pick_crop(const Scan& scan, const CropSetOptions& options, uint64_t seed);

// Why a crop would be rejected, or nothing when it passes.
std::optional<std::string> crop_rejection(const Environment& env, const CropFilter& filter,
                                          Ecs* ecs_out = nullptr);

}  // namespace mpb

#include "mpbench/map/real_crops.hpp"

#include <cmath>
#include <sstream>

#include "mpbench/core/rng.hpp"
#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/point_cloud.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

// Half extents of the crop's bounding box in the scan frame.
Eigen::Vector3d footprint_half(const Eigen::Vector3d& size, double yaw) {
  const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
  return {(c * size.x() + s * size.y()) / 2, (s * size.x() + c * size.y()) / 2, size.z() / 2};
}

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

nlohmann::json to_json(const CropPose& pose) {
  return {{"centre", {pose.centre.x(), pose.centre.y(), pose.centre.z()}},
          {"yaw", pose.yaw},
          {"size", {pose.size.x(), pose.size.y(), pose.size.z()}}};
}

Result<CropPose> crop_pose_from_json(const nlohmann::json& j) {
  auto vec3 = [&](const char* key, Eigen::Vector3d& out) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_array() || j[key].size() != 3)
      return false;
    for (int a = 0; a < 3; ++a) {
      if (!j[key][a].is_number()) return false;
      out[a] = j[key][a].get<double>();
    }
    return out.allFinite();
  };
  CropPose pose;
  if (!vec3("centre", pose.centre) || !vec3("size", pose.size) || !j.contains("yaw") ||
      !j["yaw"].is_number() || (pose.size.array() <= 0).any())
    return invalid_argument(
        "a crop must be {\"centre\": [x, y, z], \"yaw\": rad, \"size\": "
        "[sx, sy, sz] (positive)}, got " +
        j.dump());
  pose.yaw = j["yaw"].get<double>();
  return pose;
}

Result<Environment> crop_environment(const Scan& scan, const CropPose& pose) {
  const Eigen::Matrix3d r = yaw_rotation(pose.yaw);
  // Crop frame q in [0, size]: p_scan = centre + R (q - size / 2).
  const Eigen::Vector3d to_crop = pose.size / 2 - r.transpose() * pose.centre;
  const Eigen::AlignedBox3d frame(Eigen::Vector3d::Zero(), pose.size);
  json params = scan.info;
  params["source"] = scan.name;
  params["format"] = scan.format;
  params["source_id"] = scan.content_id;
  Environment env;
  if (const auto* cloud = std::get_if<PointSet>(&scan.geometry)) {
    const Eigen::Vector3d reach = footprint_half(pose.size, pose.yaw);
    const Eigen::AlignedBox3d near(pose.centre - reach, pose.centre + reach);
    std::vector<Eigen::Vector3d> inside;
    for (const auto& p : cloud->points) {
      if (!near.contains(p)) continue;  // cheap test before the rotation
      const Eigen::Vector3d q = r.transpose() * p + to_crop;
      if (frame.contains(q)) inside.push_back(q);
    }
    if (inside.empty()) return invalid_argument("the crop holds none of the scan's points");
    params["points"] = inside.size();
    env.source = PointSet{std::move(inside)};
  } else {
    const auto& boxes = std::get<BoxSet>(scan.geometry);
    BoxSet placed = boxes_within(boxes.moved(-pose.yaw, to_crop), frame);
    if (placed.occupied.empty())
      return invalid_argument("the crop holds none of the octree's occupied leaves");
    params["occupied_leaves"] = placed.occupied.size();
    params.erase("free_leaves");
    env.source = std::move(placed);
  }
  params.erase("crop");
  params["crop"] = to_json(pose);
  env.record.kind = "real";
  env.record.params = std::move(params);
  env.origin = Eigen::Vector3d::Zero();
  env.size = pose.size;
  return env;
}

std::optional<std::string> crop_rejection(const Environment& env, const CropFilter& filter,
                                          Ecs* ecs_out) {
  const Ecs ecs = compute_ecs(env.rasterize(filter.robot_radius));
  if (ecs_out) *ecs_out = ecs;
  if (ecs.density < filter.min_density)
    return "trivial: ECS density " + number(ecs.density) + " is below min_density " +
           number(filter.min_density);
  // The trials' planning map (experiment/map_instance.cpp): the floor is an obstacle too.
  const VoxelMap inflated = inflated_with_faces(env.rasterize(filter.resolution), filter.inflation,
                                                FaceMargins::floor(filter.inflation));
  if (sample_problems(inflated, env.record, 1, /*seed=*/1, filter.min_problem_distance).empty())
    return "infeasible: no start-goal pair " + number(filter.min_problem_distance) +
           " m apart is connected on the inflated map";
  return std::nullopt;
}

Result<CropPick> pick_crop(const Scan& scan, const CropSetOptions& options, uint64_t seed) {
  const Eigen::Vector3d extent = scan.bounds.sizes();
  for (int a = 0; a < 3; ++a)
    if (options.size[a] > extent[a]) {
      std::ostringstream m;
      m << "a crop of " << options.size.transpose() << " m does not fit in " << scan.name
        << ", whose bounds are " << extent.transpose() << " m: choose a smaller 'size'";
      return invalid_argument(m.str());
    }
  Rng rng(seed);
  std::string last = "no attempt was made";
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    // Four draws per attempt whatever happens, so the stream does not depend on outcomes.
    const double yaw = options.yaw ? rng.uniform(0, 2 * M_PI) : 0.0;
    const Eigen::Vector3d u(rng.uniform(), rng.uniform(), rng.uniform());
    const Eigen::Vector3d half = footprint_half(options.size, yaw);
    const Eigen::Vector3d lo = scan.bounds.min() + half, hi = scan.bounds.max() - half;
    if ((lo.array() > hi.array()).any()) {
      last = "the turned crop does not fit in the scan's bounds";
      continue;
    }
    CropPick pick;
    pick.pose.size = options.size;
    pick.pose.yaw = yaw;
    pick.pose.centre = lo + u.cwiseProduct(hi - lo);
    pick.attempt = attempt;
    auto env = crop_environment(scan, pick.pose);
    if (!env) {
      last = "trivial: " + env.error().message;
      continue;
    }
    if (auto why = crop_rejection(*env, options.filter, &pick.ecs)) {
      last = *why;
      continue;
    }
    env->record.params["attempt"] = attempt;
    pick.environment = std::move(*env);
    return pick;
  }
  return Error{"no_crop", "no crop of " + scan.name + " passed the filter in " +
                              std::to_string(options.max_attempts) + " attempts (last: " + last +
                              ")"};
}

}  // namespace mpb

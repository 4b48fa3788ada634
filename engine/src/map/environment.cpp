#include "mpbench/map/environment.hpp"

#include <algorithm>
#include <cmath>

#include "mpbench/map/maze.hpp"
#include "mpbench/map/obstacle.hpp"

namespace mpb {
namespace {

VoxelMap voxelize_points(const PointSet& cloud, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& size, double resolution) {
  VoxelMap map = VoxelMap::covering(origin, size, resolution);
  const Eigen::Vector3i top = map.dims() - Eigen::Vector3i::Ones();
  for (const auto& p : cloud.points) {
    // floor((p - origin) / res), clamped into the grid: a point on the far face of the box
    // belongs to the last cell.
    Eigen::Vector3i i;
    for (int a = 0; a < 3; ++a)
      i[a] = static_cast<int>(
          std::clamp(std::floor((p[a] - origin[a]) / resolution), 0.0, double(top[a])));
    map.set_occupied(i);
  }
  return map;
}

VoxelMap resample(const VoxelMap& stored, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& size, double resolution) {
  VoxelMap map = VoxelMap::covering(origin, size, resolution);
  if (resolution == stored.resolution() && origin == stored.origin() &&
      map.dims() == stored.dims()) {
    map.occupancy() = stored.occupancy();
    return map;
  }
  // A new cell is occupied if its centre lies in an occupied stored cell ...
  for (size_t k = 0; k < map.cell_count(); ++k) {
    const Eigen::Vector3i j = stored.to_index(map.to_center(map.unlinear(k)));
    if (stored.in_bounds(j) && stored.occupied(j)) map.set_occupied(k);
  }
  // ... or contains the centre of an occupied stored cell (coarsening keeps thin walls).
  for (size_t k = 0; k < stored.cell_count(); ++k) {
    if (!stored.occupied(k)) continue;
    const Eigen::Vector3i j = map.to_index(stored.to_center(stored.unlinear(k)));
    if (map.in_bounds(j)) map.set_occupied(j);
  }
  return map;
}

}  // namespace

VoxelMap Environment::rasterize(double resolution) const {
  VoxelMap map = std::visit(
      [&](const auto& s) -> VoxelMap {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Scene>)
          return mpb::rasterize(s, origin, size, resolution);
        else if constexpr (std::is_same_v<T, PointSet>)
          return voxelize_points(s, origin, size, resolution);
        else if constexpr (std::is_same_v<T, BoxSet>)
          return rasterize_boxes(s, origin, size, resolution);
        else
          return resample(s, origin, size, resolution);
      },
      source);
  map.record = record;
  return map;
}

std::vector<std::string> generator_kinds() {
  return {"maze", "obstacle"};
}

Result<ParamSpecs> generator_params(const std::string& kind) {
  if (kind == "maze") return maze_params();
  if (kind == "obstacle") return obstacle_params();
  return invalid_argument("unknown map kind '" + kind + "' (known: maze, obstacle)");
}

Result<Eigen::Vector3d> generated_size_bound(const std::string& kind,
                                             const nlohmann::json& params) {
  auto specs = generator_params(kind);
  if (!specs) return specs.error();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  const char* keys[3] = {"size_x", "size_y", "size_z"};
  for (int a = 0; a < 3; ++a) {
    const ParamSpec* spec = nullptr;
    for (const auto& s : *specs)
      if (s.name == keys[a]) spec = &s;
    if (!spec) return invalid_argument("map kind '" + kind + "' declares no " + keys[a]);
    size[a] = spec->default_value;
    if (!params.is_object() || !params.contains(keys[a])) continue;
    const nlohmann::json& v = params[keys[a]];
    const nlohmann::json& top = v.is_array() && v.size() == 2 ? v[1] : v;
    if (!top.is_number()) return invalid_argument(std::string(keys[a]) + " must be a number");
    size[a] = top.get<double>();
  }
  return size;
}

Result<Environment> generate_environment(const std::string& kind, const nlohmann::json& params,
                                         uint64_t seed) {
  auto specs = generator_params(kind);
  if (!specs) return specs.error();
  auto values = resolve_params(*specs, params, kind);
  if (!values) return values.error();
  if (kind == "maze") return generate_maze(*values, seed);
  return generate_obstacle(std::move(*values), params, seed);
}

Environment environment_from_voxels(VoxelMap map) {
  Environment env;
  env.record = map.record;
  env.origin = map.origin();
  env.size = map.size();
  env.source = std::move(map);
  return env;
}

Result<Environment> environment_for_map(const VoxelMap& map) {
  const std::string& kind = map.record.kind;
  if (kind != "maze" && kind != "obstacle") return environment_from_voxels(map);
  auto env = generate_environment(kind, map.record.params, map.record.seed);
  if (!env) return env.error();
  // The regenerated box must hold the stored grid (the grid may round the size up).
  const double tol = map.resolution() + 1e-9;
  if ((env->origin - map.origin()).norm() > 1e-9)
    return Error{"invalid_argument", "map record does not match the map: origin differs"};
  if (((env->size - map.size()).array().abs() > tol).any())
    return Error{"invalid_argument", "map record does not match the map: size differs"};
  return env;
}

Result<Ecs> ecs_of_map(const VoxelMap& map, double robot_radius, const AdmissionLimits& limits) {
  auto env = environment_for_map(map);
  if (!env) return env.error();
  if (auto s =
          admit_box("ECS grid at the robot radius", env->origin, env->size, robot_radius, limits);
      !s)
    return s.error();
  return compute_ecs(env->rasterize(robot_radius));
}

}  // namespace mpb

#pragma once
// An Environment is a map at no particular resolution: the analytic Scene of a generated map,
// the points of an imported cloud, or the voxels of a stored .mpmap file. Rasterising it at
// the ECS resolution and at the planning resolution gives the two VoxelMaps of one map.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/map/box_set.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/map_record.hpp"
#include "mpbench/map/scene.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

// Points of an imported cloud, in double precision, already cropped to the environment box.
struct PointSet {
  std::vector<Eigen::Vector3d> points;
};

struct Environment {
  MapRecord record;  // kind, resolved params, seed, fixed_problem (maze)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  // What the map is made of. Scene: a cell is occupied iff its centre is inside a primitive.
  // PointSet: a cell is occupied iff a point falls in it (floor((p - origin) / res), clamped).
  // VoxelMap: resampled, see rasterize(). BoxSet (an octree's leaves): a cell is occupied iff
  // it overlaps a box (box_set.hpp).
  std::variant<Scene, PointSet, VoxelMap, BoxSet> source;

  // dims = ceil(size / resolution). For a stored VoxelMap at another resolution, a new cell is
  // occupied iff its centre lies in an occupied stored cell or it contains the centre of one
  // (so coarsening keeps thin walls and refining keeps every block); at the stored resolution
  // and origin this is the identity. The record is copied into the result.
  VoxelMap rasterize(double resolution) const;
};

// The generators' parameters ("maze", "obstacle"); an unknown kind is an error.
Result<ParamSpecs> generator_params(const std::string& kind);
std::vector<std::string> generator_kinds();

// The largest box (from the origin 0) a generator can make with `params`, whose values may be
// [lo, hi] ranges (an experiment's map set): size_x, size_y, size_z at their given value, the top
// of their range, or their default. What admission checks before generating.
Result<Eigen::Vector3d> generated_size_bound(const std::string& kind, const nlohmann::json& params);

// Resolves `params` against the kind's specs (unknown key or out of range: an error naming the
// key), draws the parameters whose defaults are random, and generates. record.params holds
// every resolved value, so generate_environment(kind, record.params, seed) gives the same map.
Result<Environment> generate_environment(const std::string& kind, const nlohmann::json& params,
                                         uint64_t seed);

// A stored map (e.g. a loaded .mpmap) as an environment: its box and record are the map's.
Environment environment_from_voxels(VoxelMap map);

// The environment a map's record describes: generated maps are regenerated from their kind,
// parameters and seed (so the ECS comes from the scene, as the paper requires); any other map
// falls back to environment_from_voxels. An error if regeneration fails or disagrees with the
// map's box.
Result<Environment> environment_for_map(const VoxelMap& map);

// The ECS of a stored map as the runner computes it: the environment_for_map scene rasterised at
// the robot radius (`mpbench map ecs`, `mpbench recommend --map`). The ECS grid is admitted
// against `limits` first.
Result<Ecs> ecs_of_map(const VoxelMap& map, double robot_radius,
                       const AdmissionLimits& limits = {});

}  // namespace mpb

#pragma once
// A map of an experiment, ready to plan on: generated (or loaded) from the spec and its index
// alone, so every shard, thread and server worker builds the same map.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mpbench/core/result.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

class ClearanceMap;

struct MapInstance {
  int index = 0;
  std::string id;     // content id "<kind>-<16 hex digits>": same map, same id, in any run
  MapRecord record;   // kind, resolved generator parameters (ranges drawn), seed
  VoxelMap planning;  // at spec.resolution, un-inflated (collision checks)
  VoxelMap inflated;  // planning inflated by spec.inflation (front-ends, corridors)
  Ecs ecs;            // at the robot radius
  std::vector<Problem> problems;  // feasibility-filtered; fewer than asked when sampling fails
  std::shared_ptr<const ClearanceMap> clearance;  // distance to obstacles of `planning`
  std::string error;  // non-empty: the map could not be made; its trials fail at stage "map"
};

// A stand-in for a map that could not be made, so its trials still get (failed) lines.
MapInstance unavailable_map(const ExperimentSpec& spec, int map_index, std::string error);

// Which map set and which member of it a global map index names.
struct MapSlot {
  size_t set = 0;
  int member = 0;
};
MapSlot map_slot(const ExperimentSpec& spec, int map_index);

// The generator parameters of map `map_index`: [lo, hi] ranges drawn with the map's seed.
nlohmann::json draw_map_params(const ExperimentSpec& spec, int map_index);
uint64_t map_seed(const ExperimentSpec& spec, int map_index);

// The faces of the map box the robot's body keeps off, as obstacles: the floor, inflated by the
// planning inflation (docs/maps.md, "Keeping the body off the floor"). The planning map, the
// problems and the corridor all use it.
FaceMargins body_faces(const ExperimentSpec& spec);

// The map the front-ends and the corridor plan on: `planning` inflated by spec.inflation, with
// the floor an obstacle inflated alike (body_faces).
VoxelMap trial_inflated_map(const ExperimentSpec& spec, const VoxelMap& planning);

// The problems the trials of a map fly: spec.problems_per_map pairs sampled on `inflated` (made
// by trial_inflated_map from `planning`) with the robot's body (radius + the corridor's clearance
// margin) and the floor rule, seeded from the map's seed as the trials record it (`map_seed`).
// prepare_map and `mpbench map problems` both call it, so the CLI prints what the trials use.
std::vector<Problem> trial_problems(const ExperimentSpec& spec, const VoxelMap& planning,
                                    const VoxelMap& inflated, const MapRecord& record,
                                    uint64_t map_seed);

// A map of a results database, as the host hands it to the engine: the voxels and the uid the
// database knows it by (the trials then link to that row instead of adding a copy).
struct StoredMap {
  VoxelMap map;
  std::string uid;
  std::string cloud;         // the uploaded scan's bytes, when the map was made from one
  std::string cloud_format;  // its format (pcd, ply, xyz, las, bt, ot)
};
using StoredMapLoader = std::function<Result<StoredMap>(int64_t id)>;

// `load_stored` is needed only for map sets of kind "db" (and "real" sets cut from a stored
// map); without it their maps fail with a message saying so. `scans` shares the scans of "real"
// sets between the maps cut from them; without it each map reads its scan anew.
Result<MapInstance> prepare_map(const ExperimentSpec& spec, int map_index,
                                const StoredMapLoader& load_stored = nullptr,
                                ScanCache* scans = nullptr);

}  // namespace mpb

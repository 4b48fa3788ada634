#pragma once
// Maps of the results database as experiment inputs: the loader the engine calls for map sets of
// kind "db" ({"kind":"db","ids":[12,13]}), the check the server runs before it queues one, and
// the voxels of a generated map imported from result lines, regenerated on first use.
#include <optional>
#include <string>

#include "mpbench/core/result.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"

namespace mpb::db {

// The map row with its encoded voxels (`data`). A maze or obstacle map imported from result
// lines (encoding "generator") has no voxels yet but its record (kind, params, seed,
// resolution): the first call regenerates them exactly as the runner made them, stores them and
// returns the row (later calls read them). Errors: code "not_found" for no such map,
// "no_voxels" for a map that has none and cannot be regenerated (a real map imported from lines).
Result<MapRow> map_with_voxels(Database& database, int64_t id);

// Reads the map's voxels (map_with_voxels) and its uid. The loader keeps a reference to
// `database`.
StoredMapLoader stored_map_loader(Database& database);

// The first id of a "db" map set that names no map with voxels, as a message; nothing when all
// are usable (stored or regenerable). Cheap: reads no voxels.
std::optional<std::string> check_stored_maps(Database& database, const ExperimentSpec& spec);

}  // namespace mpb::db

#pragma once
// Maps of the results database as experiment inputs: the loader the engine calls for map sets of
// kind "db" ({"kind":"db","ids":[12,13]}), and the check the server runs before it queues one.
#include <optional>
#include <string>

#include "mpbench/db/database.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"

namespace mpb::db {

// Reads the map's encoded voxels and its uid; "no map 12 in the database" or "map 12 has no
// stored voxels" otherwise. The loader keeps a reference to `database`.
StoredMapLoader stored_map_loader(Database& database);

// The first id of a "db" map set that names no map with voxels, as a message; nothing when all
// are usable. Cheap: reads no voxels.
std::optional<std::string> check_stored_maps(Database& database, const ExperimentSpec& spec);

}  // namespace mpb::db

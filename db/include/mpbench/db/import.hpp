#pragma once
// Loading runner output (result lines from `mpbench run` or its shards) into the database.
// Idempotent: a trial's identity is (experiment name, map uid, problem index, front-end,
// back-end, seed), so importing a file twice adds nothing.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct ImportCounts {
  int64_t lines = 0, added = 0, duplicates = 0, experiments_created = 0, maps_created = 0;
};

// Each line goes to the experiment named by its "experiment" key (or `default_name`), created
// with status done when absent; its map (by map_uid) is created from the line's map fields and
// ECS when absent (without voxels: a line does not carry them). Run inside one transaction.
ImportCounts import_lines(Connection& c, const std::vector<nlohmann::json>& lines,
                          const std::string& default_name);

}  // namespace mpb::db

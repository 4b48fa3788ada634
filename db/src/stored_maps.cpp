#include "mpbench/db/stored_maps.hpp"

#include <cmath>

#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb::db {
namespace {

std::optional<std::string> unusable(const std::optional<MapRow>& row, int64_t id) {
  const std::string name = "map " + std::to_string(id);
  if (!row) return "no " + name + " in the database";
  if (row->encoding != "mpmap" && row->encoding != "generator")
    return name + " has no stored voxels (encoding '" + row->encoding + "')";
  return std::nullopt;
}

// The generator's map at the row's resolution, checked against the grid the row records.
Result<std::string> regenerate(const MapRow& row) {
  auto env = generate_environment(row.kind, row.params, static_cast<uint64_t>(row.seed));
  if (!env) return env.error();
  const VoxelMap grid = env->rasterize(row.resolution);
  for (int k = 0; k < 3; ++k)
    if (std::fabs(grid.size()[k] - row.size[k]) > 1e-6 ||
        std::fabs(grid.origin()[k] - row.origin[k]) > 1e-6)
      return invalid_argument("regenerating map " + std::to_string(row.id) +
                              " gives another grid than its record: the generator has changed");
  return encode_mpmap(grid);
}

}  // namespace

Result<MapRow> map_with_voxels(Database& database, int64_t id) {
  auto row = database.read([&](Connection& c) { return get_map(c, id, true); });
  if (!row) return Error{"not_found", "no map " + std::to_string(id) + " in the database"};
  if (row->encoding == "mpmap" && !row->data.empty()) return *row;
  if (row->encoding != "generator")
    return Error{"no_voxels", "map " + std::to_string(id) +
                                  " has no stored voxels (it was imported from result lines and "
                                  "its kind '" +
                                  row->kind + "' cannot be regenerated)"};
  auto data = regenerate(*row);  // outside the write lock: it may take a while
  if (!data) return Error{"no_voxels", data.error().message};
  database.write([&](Connection& c) { set_map_voxels(c, id, *data); });
  row->data = std::move(*data);
  row->encoding = "mpmap";
  return *row;
}

StoredMapLoader stored_map_loader(Database& database) {
  return [&database](int64_t id) -> Result<StoredMap> {
    auto row = map_with_voxels(database, id);
    if (!row) return invalid_argument(row.error().message);
    auto map = decode_mpmap(row->data);
    if (!map) return invalid_argument("map " + std::to_string(id) + ": " + map.error().message);
    return StoredMap{std::move(*map), row->uid, std::move(row->cloud), row->cloud_format};
  };
}

std::optional<std::string> check_stored_maps(Database& database, const ExperimentSpec& spec) {
  for (size_t s = 0; s < spec.maps.size(); ++s) {
    std::vector<int64_t> ids = spec.maps[s].ids;
    if (spec.maps[s].kind == "real" && spec.maps[s].real.source_map_id > 0)
      ids = {spec.maps[s].real.source_map_id};  // the map real crops are cut from
    else if (spec.maps[s].kind != "db")
      continue;
    for (int64_t id : ids) {
      auto row = database.read([&](Connection& c) { return get_map(c, id, false); });
      if (auto bad = unusable(row, id)) return "maps[" + std::to_string(s) + "]: " + *bad;
    }
  }
  return std::nullopt;
}

}  // namespace mpb::db

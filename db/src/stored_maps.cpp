#include "mpbench/db/stored_maps.hpp"

#include "mpbench/db/maps.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb::db {
namespace {

std::optional<std::string> unusable(const std::optional<MapRow>& row, int64_t id) {
  const std::string name = "map " + std::to_string(id);
  if (!row) return "no " + name + " in the database";
  if (row->encoding != "mpmap")
    return name + " has no stored voxels (encoding '" + row->encoding + "')";
  return std::nullopt;
}

}  // namespace

StoredMapLoader stored_map_loader(Database& database) {
  return [&database](int64_t id) -> Result<StoredMap> {
    auto row = database.read([&](Connection& c) { return get_map(c, id, true); });
    if (auto bad = unusable(row, id)) return invalid_argument(*bad);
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

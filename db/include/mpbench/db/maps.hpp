#pragma once
// Maps and their ECS. A map row is keyed by `uid`, the runner's content id (kind-seed-hash), so
// every experiment that generates the same map shares one row.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct EcsRow {
  double density = 0, clutter = 0, structure = 0, radius = 0.2;
  int64_t cells = 0, occupied = 0;
};

struct MapRow {
  int64_t id = 0;
  std::string uid;
  std::string name;
  std::string kind;
  nlohmann::json params = nlohmann::json::object();
  int64_t seed = 0;
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 3> size{0, 0, 0};
  double resolution = 0;
  std::array<int64_t, 3> dims{0, 0, 0};
  // "mpmap": `data` holds an encoded .mpmap; "generator": no voxels yet, but kind, params, seed
  // and resolution regenerate them (a map imported from result lines, stored_maps.hpp);
  // "none": no voxels.
  std::string encoding = "none";
  std::string data;   // loaded only by get_map(..., with_data = true)
  std::string cloud;  // source cloud bytes of a real map (same)
  std::string cloud_format;
  std::string created;
  std::optional<EcsRow> ecs;
};

struct MapFilter {
  std::string kind;  // empty: any
  int64_t limit = 100;
  int64_t offset = 0;
  bool newest_first = false;  // order by id descending (the latest upload on the first page)
};

// Inserts `m` (id and created are filled in) unless a map with its uid exists; returns the id
// either way. Writes the ECS row too when m.ecs is set.
int64_t upsert_map(Connection& c, MapRow& m);
// Stores a map's encoded voxels (encoding becomes "mpmap").
void set_map_voxels(Connection& c, int64_t id, const std::string& mpmap);
void put_ecs(Connection& c, int64_t map_id, const EcsRow& e);
std::optional<MapRow> get_map(Connection& c, int64_t id, bool with_data = false);
std::optional<int64_t> find_map_id(Connection& c, const std::string& uid);
std::vector<MapRow> list_maps(Connection& c, const MapFilter& f);
int64_t count_maps(Connection& c, const std::string& kind = "");

nlohmann::json map_to_json(const MapRow& m);

}  // namespace mpb::db

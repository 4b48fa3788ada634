#include "mpbench/db/maps.hpp"

namespace mpb::db {

namespace {

constexpr const char* kMapColumns =
    "m.id, m.uid, m.name, m.kind, m.params, m.seed, m.origin_x, m.origin_y, m.origin_z, "
    "m.size_x, m.size_y, m.size_z, m.resolution, m.nx, m.ny, m.nz, m.encoding, m.created, "
    "m.cloud_format, e.density, e.clutter, e.structure, e.radius, e.cells, e.occupied";

MapRow read_map_row(Statement& st) {
  MapRow m;
  m.id = st.int64(0);
  m.uid = st.text(1);
  m.name = st.text(2);
  m.kind = st.text(3);
  m.params = nlohmann::json::parse(st.text(4), nullptr, false);
  if (m.params.is_discarded()) m.params = nlohmann::json::object();
  m.seed = st.int64(5);
  for (int k = 0; k < 3; ++k) {
    m.origin[k] = st.real(6 + k);
    m.size[k] = st.real(9 + k);
    m.dims[k] = st.int64(13 + k);
  }
  m.resolution = st.real(12);
  m.encoding = st.text(16);
  m.created = st.text(17);
  m.cloud_format = st.text(18);
  if (!st.is_null(19))
    m.ecs = EcsRow{st.real(19), st.real(20), st.real(21), st.real(22), st.int64(23), st.int64(24)};
  return m;
}

}  // namespace

void put_ecs(Connection& c, int64_t map_id, const EcsRow& e) {
  Statement st(c,
               "INSERT INTO ecs (map_id, density, clutter, structure, radius, cells, occupied) "
               "VALUES (?,?,?,?,?,?,?) ON CONFLICT(map_id) DO UPDATE SET density=excluded.density, "
               "clutter=excluded.clutter, structure=excluded.structure, radius=excluded.radius, "
               "cells=excluded.cells, occupied=excluded.occupied");
  st.bind_all(map_id, e.density, e.clutter, e.structure, e.radius, e.cells, e.occupied).run();
}

std::optional<int64_t> find_map_id(Connection& c, const std::string& uid) {
  Statement st(c, "SELECT id FROM maps WHERE uid = ?");
  st.bind(1, uid);
  if (!st.step()) return std::nullopt;
  return st.int64(0);
}

int64_t upsert_map(Connection& c, MapRow& m) {
  if (auto id = find_map_id(c, m.uid)) {
    m.id = *id;
    // An imported map may have arrived without its ECS; fill it in when it is known now.
    if (m.ecs) {
      Statement has(c, "SELECT 1 FROM ecs WHERE map_id = ?");
      has.bind(1, m.id);
      if (!has.step()) put_ecs(c, m.id, *m.ecs);
    }
    return m.id;
  }
  if (m.created.empty()) m.created = now_iso();
  Statement st(c,
               "INSERT INTO maps (uid, name, kind, params, seed, origin_x, origin_y, origin_z, "
               "size_x, size_y, size_z, resolution, nx, ny, nz, encoding, data, cloud, "
               "cloud_format, created) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  st.bind_all(m.uid, m.name, m.kind, m.params.dump(), m.seed, m.origin[0], m.origin[1], m.origin[2],
              m.size[0], m.size[1], m.size[2], m.resolution, m.dims[0], m.dims[1], m.dims[2],
              m.encoding);
  if (m.data.empty())
    st.bind_null(17);
  else
    st.bind_blob(17, m.data);
  if (m.cloud.empty())
    st.bind_null(18);
  else
    st.bind_blob(18, m.cloud);
  st.bind(19, m.cloud_format).bind(20, m.created);
  st.run();
  m.id = c.last_insert_id();
  if (m.ecs) put_ecs(c, m.id, *m.ecs);
  return m.id;
}

void set_map_voxels(Connection& c, int64_t id, const std::string& mpmap) {
  Statement st(c, "UPDATE maps SET data = ?, encoding = 'mpmap' WHERE id = ?");
  st.bind_blob(1, mpmap).bind(2, id).run();
}

std::optional<MapRow> get_map(Connection& c, int64_t id, bool with_data) {
  Statement st(c, std::string("SELECT ") + kMapColumns +
                      " FROM maps m LEFT JOIN ecs e ON e.map_id = m.id WHERE m.id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  MapRow m = read_map_row(st);
  if (with_data) {
    Statement d(c, "SELECT data, cloud FROM maps WHERE id = ?");
    d.bind(1, id);
    if (d.step()) {
      m.data = d.blob(0);
      m.cloud = d.blob(1);
    }
  }
  return m;
}

std::vector<MapRow> list_maps(Connection& c, const MapFilter& f) {
  Statement st(c, std::string("SELECT ") + kMapColumns +
                      " FROM maps m LEFT JOIN ecs e ON e.map_id = m.id"
                      " WHERE (?1 = '' OR m.kind = ?1) ORDER BY m.id" +
                      (f.newest_first ? " DESC" : "") + " LIMIT ?2 OFFSET ?3");
  st.bind(1, f.kind).bind(2, f.limit).bind(3, f.offset);
  std::vector<MapRow> out;
  while (st.step()) out.push_back(read_map_row(st));
  return out;
}

int64_t count_maps(Connection& c, const std::string& kind) {
  Statement st(c, "SELECT COUNT(*) FROM maps WHERE (?1 = '' OR kind = ?1)");
  st.bind(1, kind);
  st.step();
  return st.int64(0);
}

nlohmann::json map_to_json(const MapRow& m) {
  nlohmann::json j = {{"id", m.id},
                      {"uid", m.uid},
                      {"name", m.name},
                      {"kind", m.kind},
                      {"seed", m.seed},
                      {"params", m.params},
                      {"origin", m.origin},
                      {"size", m.size},
                      {"resolution", m.resolution},
                      {"dims", m.dims},
                      // generated maps imported from lines have theirs on first use
                      {"has_voxels", m.encoding == "mpmap" || m.encoding == "generator"},
                      {"created", m.created}};
  if (m.ecs)
    j["ecs"] = {{"density", m.ecs->density},
                {"clutter", m.ecs->clutter},
                {"structure", m.ecs->structure},
                {"radius", m.ecs->radius}};
  else
    j["ecs"] = nullptr;
  return j;
}

}  // namespace mpb::db

#include "mpbench/db/ecs_scatter.hpp"

#include <string>

namespace mpb::db {

nlohmann::json ecs_scatter(Connection& c, int64_t experiment_id) {
  // Per (map, pair): did any of its trials succeed. The inner GROUP BY walks the covering index
  // trials(map_id, frontend, backend, success) (or the experiment's), never the table.
  std::string pairs =
      "SELECT map_id, frontend, backend, MAX(success) AS ok FROM trials "
      "WHERE map_id IS NOT NULL";
  if (experiment_id != 0) pairs += " AND experiment_id = ?1";
  pairs += " GROUP BY map_id, frontend, backend";
  std::string sql =
      "SELECT m.id, m.kind, e.density, e.clutter, e.structure, COUNT(p.map_id), "
      "COUNT(CASE WHEN p.ok = 1 THEN 1 END) FROM maps m JOIN ecs e ON e.map_id = m.id ";
  sql += experiment_id == 0 ? "LEFT JOIN (" + pairs + ") p ON p.map_id = m.id "
                            : "JOIN (" + pairs + ") p ON p.map_id = m.id ";
  sql += "GROUP BY m.id ORDER BY m.id";
  Statement st(c, sql);
  if (experiment_id != 0) st.bind(1, experiment_id);
  nlohmann::json maps = nlohmann::json::array();
  while (st.step())
    maps.push_back({{"id", st.int64(0)},
                    {"kind", st.text(1)},
                    {"density", st.real(2)},
                    {"clutter", st.real(3)},
                    {"structure", st.real(4)},
                    {"pairs_total", st.int64(5)},
                    {"pairs_succeeded", st.int64(6)}});
  return {{"maps", std::move(maps)}};
}

std::string maps_version(Connection& c) {
  Statement st(c,
               "SELECT (SELECT COUNT(*) FROM maps), (SELECT COALESCE(MAX(id), 0) FROM maps), "
               "(SELECT COUNT(*) FROM ecs)");
  st.step();
  return std::to_string(st.int64(0)) + ":" + std::to_string(st.int64(1)) + ":" +
         std::to_string(st.int64(2));
}

std::string results_and_maps_version(Connection& c) {
  return results_version(c) + "/" + maps_version(c);
}

}  // namespace mpb::db

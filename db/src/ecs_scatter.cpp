#include "mpbench/db/ecs_scatter.hpp"

#include <map>
#include <string>
#include <utility>

namespace mpb::db {

nlohmann::json ecs_scatter(Connection& c, int64_t experiment_id) {
  const std::string pair = "t.frontend || '/' || t.backend";
  std::string sql = "SELECT m.id, m.kind, e.density, e.clutter, e.structure, COUNT(DISTINCT " +
                    pair + "), COUNT(DISTINCT CASE WHEN t.success = 1 THEN " + pair +
                    " END) FROM maps m JOIN ecs e ON e.map_id = m.id ";
  sql += experiment_id == 0 ? "LEFT JOIN trials t ON t.map_id = m.id "
                            : "JOIN trials t ON t.map_id = m.id AND t.experiment_id = ?1 ";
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

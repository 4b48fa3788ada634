#include "mpbench/db/recommend.hpp"

#include <string>

namespace mpb::db {

std::vector<MapPairOutcome> map_pair_outcomes(Connection& c, int64_t experiment_id) {
  // Compute time as in Table II: front-end + corridor + back-end of each successful trial.
  const std::string ok = "t.success = 1";
  std::string sql =
      "SELECT t.map_id, m.kind, e.density, e.clutter, e.structure, t.frontend, t.backend, "
      "COUNT(*), COUNT(CASE WHEN " +
      ok + " THEN 1 END), COUNT(CASE WHEN t.collision = 1 THEN 1 END), " + "TOTAL(CASE WHEN " + ok +
      " THEN COALESCE(t.frontend_ms, 0) + COALESCE(t.corridor_ms, 0) + "
      "COALESCE(t.backend_ms, 0) END), "
      "COUNT(CASE WHEN " +
      ok + " THEN 1 END), TOTAL(CASE WHEN " + ok + " THEN t.duration_s END), COUNT(CASE WHEN " +
      ok + " AND t.duration_s IS NOT NULL THEN 1 END), TOTAL(CASE WHEN " + ok +
      " THEN t.jerk_integral END), COUNT(CASE WHEN " + ok +
      " AND t.jerk_integral IS NOT NULL THEN 1 END) "
      "FROM trials t JOIN maps m ON m.id = t.map_id JOIN ecs e ON e.map_id = t.map_id ";
  if (experiment_id != 0) sql += "WHERE t.experiment_id = ?1 ";
  sql += "GROUP BY t.map_id, t.frontend, t.backend ORDER BY t.map_id, t.frontend, t.backend";
  Statement st(c, sql);
  if (experiment_id != 0) st.bind(1, experiment_id);
  std::vector<MapPairOutcome> out;
  while (st.step()) {
    MapPairOutcome o;
    o.map_id = st.int64(0);
    o.map_kind = st.text(1);
    o.ecs = {st.real(2), st.real(3), st.real(4)};
    o.frontend = st.text(5);
    o.backend = st.text(6);
    o.trials = st.int64(7);
    o.successes = st.int64(8);
    o.collisions = st.int64(9);
    o.compute_ms = st.real(10);
    o.compute_n = st.int64(11);
    o.duration_s = st.real(12);
    o.duration_n = st.int64(13);
    o.jerk = st.real(14);
    o.jerk_n = st.int64(15);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace mpb::db

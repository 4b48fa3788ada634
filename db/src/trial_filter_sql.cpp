#include "mpbench/db/trial_filter_sql.hpp"

namespace mpb::db {

std::string trial_filter_where(const TrialFilter& f) {
  std::string where = " WHERE experiment_id = ?1";
  if (!f.map_kind.empty()) where += " AND map_kind = ?2";
  if (!f.frontend.empty()) where += " AND frontend = ?3";
  if (!f.backend.empty()) where += " AND backend = ?4";
  if (f.success) where += " AND success = ?5";
  if (f.map_id) where += " AND map_id = ?6";
  return where;
}

void bind_trial_filter(Statement& st, int64_t experiment_id, const TrialFilter& f) {
  st.bind(1, experiment_id);
  if (!f.map_kind.empty()) st.bind(2, f.map_kind);
  if (!f.frontend.empty()) st.bind(3, f.frontend);
  if (!f.backend.empty()) st.bind(4, f.backend);
  if (f.success) st.bind(5, *f.success);
  if (f.map_id) st.bind(6, *f.map_id);
}

}  // namespace mpb::db

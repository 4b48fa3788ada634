#include "mpbench/db/trial_filter_sql.hpp"

namespace mpb::db {

const std::string& trial_filter_where() {
  static const std::string where =
      " WHERE experiment_id = ?1 AND (?2 = '' OR map_kind = ?2) AND (?3 = '' OR frontend = ?3) "
      "AND (?4 = '' OR backend = ?4) AND (?5 IS NULL OR success = ?5) "
      "AND (?6 IS NULL OR map_id = ?6)";
  return where;
}

void bind_trial_filter(Statement& st, int64_t experiment_id, const TrialFilter& f) {
  st.bind(1, experiment_id).bind(2, f.map_kind).bind(3, f.frontend).bind(4, f.backend);
  st.bind(5, f.success).bind(6, f.map_id);
}

}  // namespace mpb::db

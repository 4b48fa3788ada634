#include "mpbench/db/result_cache.hpp"

namespace mpb::db {

std::optional<std::string> find_cached_result(Connection& c, int64_t experiment_id,
                                              const std::string& key, const std::string& version) {
  Statement st(c,
               "SELECT body FROM experiment_results_cache WHERE experiment_id = ?1 AND key = ?2 "
               "AND version = ?3");
  st.bind(1, experiment_id).bind(2, key).bind(3, version);
  if (!st.step()) return std::nullopt;
  return st.text(0);
}

void store_cached_result(Connection& c, int64_t experiment_id, const std::string& key,
                         const std::string& version, const std::string& body) {
  Statement stale(
      c, "DELETE FROM experiment_results_cache WHERE experiment_id = ?1 AND version <> ?2");
  stale.bind(1, experiment_id).bind(2, version).run();
  // REPLACE gives the row a new rowid: the newest answers have the largest.
  Statement put(c,
                "INSERT OR REPLACE INTO experiment_results_cache (experiment_id, key, version, "
                "body) VALUES (?1, ?2, ?3, ?4)");
  put.bind(1, experiment_id).bind(2, key).bind(3, version).bind(4, body).run();
  Statement oldest(c,
                   "DELETE FROM experiment_results_cache WHERE experiment_id = ?1 AND rowid NOT IN "
                   "(SELECT rowid FROM experiment_results_cache WHERE experiment_id = ?1 ORDER BY "
                   "rowid DESC LIMIT ?2)");
  oldest.bind(1, experiment_id).bind(2, kMaxCachedResultsPerExperiment).run();
}

}  // namespace mpb::db

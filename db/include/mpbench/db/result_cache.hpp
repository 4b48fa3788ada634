#pragma once
// Answers computed from one experiment's trials (its summary, the plots' aggregates), kept in
// the database beside the trials they came from, with the experiment's results version
// (experiment_results_version) at the time. A server that starts on a lab database, or a second
// server on the same file, serves them without reading a million trials again; an answer whose
// version is not the experiment's current one is never returned (a trial landed since), and is
// replaced by the next store. Rows go with their experiment (ON DELETE CASCADE).
#include <cstdint>
#include <optional>
#include <string>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

// At most this many stored answers per experiment (one per endpoint and filter): the oldest
// beyond it are dropped on store, so a crawler of filters cannot grow the file without bound.
constexpr int64_t kMaxCachedResultsPerExperiment = 256;

// The stored body for (experiment, key) if it was stored at `version`.
std::optional<std::string> find_cached_result(Connection& c, int64_t experiment_id,
                                              const std::string& key, const std::string& version);

// Stores `body` for (experiment, key) at `version`, dropping the experiment's answers of other
// versions (stale) and the oldest beyond kMaxCachedResultsPerExperiment.
void store_cached_result(Connection& c, int64_t experiment_id, const std::string& key,
                         const std::string& version, const std::string& body);

}  // namespace mpb::db

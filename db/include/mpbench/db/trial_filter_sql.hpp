#pragma once
// A TrialFilter (trials.hpp) as SQL for aggregate queries over one experiment's trials: map
// kind, front-end, back-end, success and map id; paging (after, limit, offset) is ignored.
// Only the conditions that are set are in the SQL, as equalities, so SQLite can range-scan
// the summary's covering index trials(experiment_id, map_kind, frontend, backend, success, ...)
// (trial_schema.cpp) instead of reading the rows (with a map id: trials_experiment_map_pairs).
// Parameters ?1..?6, so a query can add its own from ?7 on.
#include <cstdint>
#include <string>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

// " WHERE experiment_id = ?1 AND map_kind = ?2 ..." over the trials table (unaliased).
std::string trial_filter_where(const TrialFilter& f);
void bind_trial_filter(Statement& st, int64_t experiment_id, const TrialFilter& f);

}  // namespace mpb::db

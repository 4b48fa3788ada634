#pragma once
// A TrialFilter (trials.hpp) as SQL for aggregate queries over one experiment's trials: map
// kind, front-end, back-end, success and map id; paging (after, limit, offset) is ignored.
// Parameters ?1..?6, so a query can add its own from ?7 on.
#include <cstdint>
#include <string>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::db {

// " WHERE experiment_id = ?1 AND ..." over the trials table (unaliased).
const std::string& trial_filter_where();
void bind_trial_filter(Statement& st, int64_t experiment_id, const TrialFilter& f);

}  // namespace mpb::db

#pragma once
// The paper's Tables I and II (and the failure table) of one experiment, aggregated in SQL over
// the trials' typed columns: one GROUP BY per table, whatever the number of trials. The server's
// summary endpoint, `mpbench summarize` (result files loaded into an in-memory database) and
// `mpbench reproduce` all use this; tests/db/summary_test.cpp checks it against a reference
// implementation over the same records.
//
// Shape (docs/api.md "Summary"): {"trials", "map_kinds", "frontends", "backends", "success":
// [...], "performance": [...], "failures": [...]}. Map kinds, front-ends and back-ends are listed
// in the order in which they first appear (by trial id); Table II has one key per field of role
// `mean` in the trial record (trial_record.hpp), plus `runs` and `total_ms`.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb::db {

// Filters as for list_trials (map kind, front-end, back-end, success, map id); paging is ignored.
nlohmann::json experiment_summary(Connection& c, int64_t experiment_id, const TrialFilter& f = {});

// For result files (no database at hand): the records in a private in-memory database, then
// experiment_summary. The same numbers as the server's for the same trials.
nlohmann::json summarize_records(const std::vector<TrialRecord>& records);

}  // namespace mpb::db

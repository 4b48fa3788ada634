#pragma once
// The paper's Tables I and II (and the failure table) of one experiment, aggregated in SQL over
// the trials' typed columns: one GROUP BY per table, whatever the number of trials. The server's
// summary endpoint, `mpbench summarize` (result files loaded into an in-memory database) and
// `mpbench reproduce` all use this; tests/db/summary_test.cpp checks it against a reference
// implementation over the same records.
//
// Shape (docs/api.md "Summary"): {"trials", "groups": [{"map_kind", "frontend", "backend",
// "trials", "successes"}...], "map_kinds", "frontends", "backends", "success": [...],
// "performance": [...], "failures": [...]}. Groups, map kinds, front-ends and back-ends are
// listed in the order in which they first appear (by trial id); Table II has one key per field of
// role `mean` in the trial record (trial_record.hpp), plus `runs` and `total_ms`.
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb::db {

// Filters as for list_trials (map kind, front-end, back-end, success, map id); paging is ignored.
nlohmann::json experiment_summary(Connection& c, int64_t experiment_id, const TrialFilter& f = {});

// The number of trials that pass `f`, summed from the groups of a summary computed with filter
// `of` (the counts a trials page's total needs, without counting rows again); nullopt when the
// summary cannot tell: `f` names a map id, or `of` has a term `f` does not have the same.
std::optional<int64_t> count_from_summary(const nlohmann::json& summary, const TrialFilter& of,
                                          const TrialFilter& f);

// For result files (no database at hand): the records in a private in-memory database, then
// experiment_summary. The same numbers as the server's for the same trials.
nlohmann::json summarize_records(const std::vector<TrialRecord>& records);

}  // namespace mpb::db

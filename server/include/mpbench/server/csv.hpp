#pragma once
// results.csv: one row per trial; the columns are id, experiment_id, map_id and the trial
// record's flat columns (trial_record.hpp), the same as the database's (docs/api.md).
#include <string>
#include <vector>

#include "mpbench/db/trials.hpp"

namespace mpb::server {

std::vector<std::string> csv_columns();
std::string csv_header();
// One CSV row (RFC 4180 quoting; objects as their JSON text), newline-terminated.
std::string csv_row(const db::StoredTrial& trial);

}  // namespace mpb::server

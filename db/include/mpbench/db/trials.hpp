#pragma once
// Trials: one row per (task, back-end). Every scalar of the runner's result line is a column
// (kTrialColumns, in the order of the CSV); the whole line is kept as JSON beside them.
// A trial's identity is (experiment, map uid, problem index, front-end, back-end, seed): the
// table refuses a second row with the same identity, which makes imports idempotent.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

enum class ColumnType { text, real, integer, boolean };

struct TrialColumn {
  const char* name;  // the result line's key (and the column's name, except map_uid)
  ColumnType type;
};
// The scalar columns filled from the line, in CSV order.
const std::vector<TrialColumn>& trial_columns();

struct TrialFilter {
  std::string map_kind, frontend, backend;  // empty: any
  std::optional<bool> success;
  std::optional<int64_t> map_id;  // the maps row id (the viewer lists one map's trials)
  int64_t after = 0;              // only trials with id > after
  int64_t limit = 100;
  int64_t offset = 0;
};

// The map's content id of a result line: "map_uid" (or "map_id" when it is a string).
std::string map_uid_of(const nlohmann::json& line);

// Inserts a trial for `line` (a result line; see map_uid_of). Returns the new
// row id, or nullopt when a trial with the same identity exists.
std::optional<int64_t> insert_trial(Connection& c, int64_t experiment_id,
                                    std::optional<int64_t> task_id,
                                    std::optional<int64_t> map_row_id, const nlohmann::json& line);

// The API's Trial: the stored line plus id, experiment_id, map_id (the map's row id) and
// map_uid (the content id).
std::optional<nlohmann::json> get_trial(Connection& c, int64_t trial_id);
std::vector<nlohmann::json> list_trials(Connection& c, int64_t experiment_id, const TrialFilter& f);
// The stored result lines, in id order, for summaries (filters as list_trials, no paging).
std::vector<nlohmann::json> trial_lines(Connection& c, int64_t experiment_id, const TrialFilter& f);
int64_t count_trials_matching(Connection& c, int64_t experiment_id, const TrialFilter& f);
// A fingerprint that changes whenever any trial is added or any experiment is added or deleted
// (the only ways a trial set changes), read in O(1) from sqlite_sequence: trial ids are
// AUTOINCREMENT and never reused. Response caches key on it.
std::string results_version(Connection& c);

// artifacts_to_json of a trial, stored zlib-compressed.
void put_trajectory(Connection& c, int64_t trial_id, const nlohmann::json& artifacts);
std::optional<nlohmann::json> get_trajectory(Connection& c, int64_t trial_id);

}  // namespace mpb::db

#pragma once
// Trials: one row per (task, back-end), the trial record's fields as typed columns
// (trial_schema.hpp generates them from the field table). A trial's identity is (experiment,
// map uid, problem index, front-end, back-end, seed): the table refuses a second row with the
// same identity, which makes imports idempotent.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb::db {

struct TrialFilter {
  std::string map_kind, frontend, backend;  // empty: any
  std::optional<bool> success;
  std::optional<int64_t> map_id;  // the maps row id (the viewer lists one map's trials)
  int64_t after = 0;              // only trials with id > after (keyset pages)
  int64_t limit = 100;
  int64_t offset = 0;
};

// A stored trial: the record and where it lives.
struct StoredTrial {
  int64_t id = 0;
  int64_t experiment_id = 0;
  std::optional<int64_t> map_id;  // the maps row, when the map is stored
  TrialRecord record;
};
// The API's Trial: the record's JSON plus id, experiment_id and map_id (the map's row id).
nlohmann::json to_api_json(const StoredTrial& t);

// Inserts many trials through prepared statements; the JSON values it interned are cached, so
// use one inserter within one transaction (Database::write) and drop it after.
class TrialInserter {
 public:
  explicit TrialInserter(Connection& c);
  // The new row id, or nullopt when a trial with the same identity exists.
  std::optional<int64_t> insert(int64_t experiment_id, std::optional<int64_t> task_id,
                                std::optional<int64_t> map_row_id, const TrialRecord& r);

 private:
  int64_t intern(const std::string& json_text);
  int64_t object_id(size_t column, const nlohmann::json& value);
  Connection& c_;
  Statement insert_, intern_, find_json_;
  std::unordered_map<std::string, int64_t> json_ids_;
  std::map<size_t, std::vector<std::pair<nlohmann::json, int64_t>>> recent_objects_;
};

// One insert (see TrialInserter).
std::optional<int64_t> insert_trial(Connection& c, int64_t experiment_id,
                                    std::optional<int64_t> task_id,
                                    std::optional<int64_t> map_row_id, const TrialRecord& r);

std::optional<StoredTrial> get_trial(Connection& c, int64_t trial_id);
// A page in id order: `after` for keyset pages (any depth in O(log n)), `offset` for the rest.
// An offset skips that many index entries one by one (0.1 s CPU at 1,000,000), so the API takes
// offsets up to kMaxTrialOffset and sends deeper pages to `after`.
constexpr int64_t kMaxTrialOffset = 10000;
std::vector<StoredTrial> list_trials(Connection& c, int64_t experiment_id, const TrialFilter& f);
int64_t count_trials_matching(Connection& c, int64_t experiment_id, const TrialFilter& f);

// A fingerprint that changes whenever any trial is added or any experiment is added or deleted
// (the only ways a trial set changes), read in O(1) from sqlite_sequence: trial ids are
// AUTOINCREMENT and never reused. Response caches over all trials key on it.
std::string results_version(Connection& c);
// The same for one experiment's trials (its largest trial id and its row): a cached summary of
// one experiment stays valid while other experiments get trials. O(log n).
std::string experiment_results_version(Connection& c, int64_t experiment_id);

// artifacts_to_json of a trial, stored zlib-compressed.
void put_trajectory(Connection& c, int64_t trial_id, const nlohmann::json& artifacts);
std::optional<nlohmann::json> get_trajectory(Connection& c, int64_t trial_id);

}  // namespace mpb::db

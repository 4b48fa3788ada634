#pragma once
// Loading runner output (result lines from `mpbench run` or its shards) into the database.
// Idempotent: a trial's identity is (experiment name, map uid, problem index, front-end,
// back-end, seed), so importing a file twice adds nothing.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/db/sqlite.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/jsonl.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb::db {

struct ImportCounts {
  int64_t lines = 0, added = 0, duplicates = 0, experiments_created = 0, maps_created = 0;
  int64_t artifacts = 0;  // trials stored with their artifacts
};

// Adds records one at a time inside one transaction (Database::write). Each goes to the
// experiment its `experiment` names (or the default name), created with status done when
// absent; its map (by map_uid) is created from the record's map fields and ECS when absent.
class ResultImporter {
 public:
  // `bulk`: many more trials than the table holds are coming; the trial indexes are built once
  // in finish() instead of updated per trial (drop_trial_indexes), so finish() must run before
  // the transaction commits.
  ResultImporter(Connection& c, std::string default_name, bool bulk = false);
  // The new trial's id, or nullopt for a trial already present. `artifacts` (artifacts_to_json's
  // shape; null for none) are stored with a new trial.
  std::optional<int64_t> add(const TrialRecord& r, const nlohmann::json& artifacts = nullptr);
  // A line as read from a result file, its artifacts unpacked; an error for malformed artifacts.
  Result<std::optional<int64_t>> add(const TrialLine& line);
  // Sets each touched experiment's total to what it holds (a shard's spec is not known); after a
  // bulk load, builds the indexes.
  ImportCounts finish();

 private:
  int64_t experiment_for(const std::string& name);
  std::optional<int64_t> map_for(const TrialRecord& r);
  Connection& c_;
  std::string default_name_;
  bool bulk_;
  TrialInserter inserter_;
  ImportCounts counts_;
  std::map<std::string, int64_t> experiments_, maps_;
  std::map<int64_t, int64_t> added_per_experiment_;
};

// Whether loading about `incoming` trials is faster with the indexes built at the end: when they
// are at least as many as the trials already stored.
bool worth_bulk_loading(Connection& c, int64_t incoming);

// Every line through a ResultImporter; a line that is not a trial record is an error naming its
// number (and nothing of the batch should be committed: run inside one transaction).
Result<ImportCounts> import_lines(Connection& c, const std::vector<nlohmann::json>& lines,
                                  const std::string& default_name);

}  // namespace mpb::db

#pragma once
// The trials table, generated from the trial record's field table (trial_record.hpp): one
// column per flat column, in its order. JSON-valued fields (resolved parameters, map params)
// repeat across thousands of trials, so they are stored once in `json_values` and the trial
// holds the row's id (`<name>_id`). A field added to the record later is added to the table by
// ensure_trial_schema() when the database is opened: adding a field stays a one-row change.
#include <string>
#include <vector>

#include "mpbench/db/sqlite.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb::db {

struct TrialSqlColumn {
  const FlatColumn* flat;
  std::string name;  // the SQL column: the flat name, or "<name>_id" for JSON values
  std::string ddl;   // "frontend_ms REAL", "success INTEGER NOT NULL DEFAULT 0"
};
const std::vector<TrialSqlColumn>& trial_sql_columns();

// CREATE TABLE for the trials table (under another name while a migration rebuilds it).
std::string create_trials_sql(const std::string& table = "trials");

// Adds the columns of fields the table lacks and the indexes the queries need. Idempotent;
// run after the migrations every time a database is opened.
void ensure_trial_schema(Connection& c);

// For a bulk load into the trials table (an import of more trials than it holds), inside the
// load's transaction: drops the secondary indexes and the trial-count trigger, so each row is
// one B-tree insert (the table's) plus the identity key's instead of six; ensure_trial_schema()
// at the end builds each index once, by a sort. The caller then adds the loaded trials to
// experiments.trial_count itself. The identity key stays: it makes the load idempotent.
void drop_trial_indexes(Connection& c);

// Migration 2: the version-1 table (34 columns and the line as JSON text) rebuilt as the
// generated table, every value read from the stored line (json_extract), objects interned.
// Needs foreign keys off (migrate() does that): the trials table is dropped and replaced.
void rebuild_trials_from_lines(Connection& c);

}  // namespace mpb::db

#include "mpbench/db/migrations.hpp"

#include <functional>
#include <string>
#include <vector>

#include "mpbench/db/trial_schema.hpp"

namespace mpb::db {

namespace {

// One migration: SQL text, or a function for a step that is generated (the trials table).
struct Migration {
  std::string sql;
  std::function<void(Connection&)> run = nullptr;
};

// Each entry is one migration; index i holds the step to version i + 1.
const std::vector<Migration> kMigrations = {
    // 1: the initial schema. Maps are shared by experiments (a map is identified by its content
    // id `uid`, the runner's map_id, so the same generated map is stored once). Trials repeat the
    // scalar metrics of the result line as columns (for filters and aggregates) and keep the line
    // itself as JSON (so fields added by the runner later survive a round trip).
    {R"sql(
CREATE TABLE maps (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  uid         TEXT NOT NULL UNIQUE,
  name        TEXT NOT NULL DEFAULT '',
  kind        TEXT NOT NULL,
  params      TEXT NOT NULL DEFAULT '{}',
  seed        INTEGER NOT NULL DEFAULT 0,
  origin_x REAL, origin_y REAL, origin_z REAL,
  size_x   REAL, size_y   REAL, size_z   REAL,
  resolution  REAL,
  nx INTEGER, ny INTEGER, nz INTEGER,
  encoding    TEXT NOT NULL DEFAULT 'none',  -- 'mpmap' (blob = encoded .mpmap) or 'none'
  data        BLOB,
  cloud       BLOB,                          -- the source point cloud of a real map
  cloud_format TEXT,
  created     TEXT NOT NULL
);
CREATE INDEX maps_kind ON maps(kind);

CREATE TABLE ecs (
  map_id    INTEGER PRIMARY KEY REFERENCES maps(id) ON DELETE CASCADE,
  density   REAL NOT NULL,
  clutter   REAL NOT NULL,
  structure REAL NOT NULL,
  radius    REAL NOT NULL,
  cells     INTEGER NOT NULL DEFAULT 0,
  occupied  INTEGER NOT NULL DEFAULT 0
);

CREATE TABLE experiments (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  name         TEXT NOT NULL,
  spec         TEXT NOT NULL,              -- canonical spec JSON
  status       TEXT NOT NULL CHECK (status IN ('queued','running','done','failed','cancelled')),
  owner        TEXT NOT NULL DEFAULT '',
  created      TEXT NOT NULL,
  started      TEXT,
  finished     TEXT,
  error        TEXT,
  total_trials INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX experiments_name ON experiments(name);

-- Problems as sampled for an experiment's map (the sampling depends on the spec).
CREATE TABLE problems (
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  map_id        INTEGER NOT NULL REFERENCES maps(id) ON DELETE CASCADE,
  map_index     INTEGER NOT NULL,
  problem_index INTEGER NOT NULL,
  start_x REAL NOT NULL, start_y REAL NOT NULL, start_z REAL NOT NULL,
  goal_x  REAL NOT NULL, goal_y  REAL NOT NULL, goal_z  REAL NOT NULL,
  PRIMARY KEY (experiment_id, map_index, problem_index)
);
CREATE INDEX problems_map ON problems(map_id);

CREATE TABLE trial_tasks (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  experiment_id  INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  task_index     INTEGER NOT NULL,
  map_index      INTEGER NOT NULL,
  problem_index  INTEGER NOT NULL,
  frontend_index INTEGER NOT NULL,
  state          TEXT NOT NULL CHECK (state IN ('queued','running','done','cancelled')),
  attempts       INTEGER NOT NULL DEFAULT 0,
  lease_owner    TEXT,
  lease_expires  TEXT,
  UNIQUE (experiment_id, task_index)
);
CREATE INDEX trial_tasks_state ON trial_tasks(state, experiment_id, task_index);

CREATE TABLE trials (
  id                  INTEGER PRIMARY KEY AUTOINCREMENT,
  experiment_id       INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  task_id             INTEGER REFERENCES trial_tasks(id) ON DELETE SET NULL,
  map_id              INTEGER REFERENCES maps(id),
  map_uid             TEXT NOT NULL,
  task_index          INTEGER,
  backend_index       INTEGER,
  map_index           INTEGER,
  map_kind            TEXT NOT NULL DEFAULT '',
  map_seed            INTEGER,
  problem_index       INTEGER NOT NULL,
  frontend            TEXT NOT NULL,
  backend             TEXT NOT NULL,
  seed                INTEGER NOT NULL,
  frontend_success    INTEGER,
  frontend_reason     TEXT,
  frontend_ms         REAL,
  frontend_length_m   REAL,
  frontend_expansions INTEGER,
  frontend_duration_s REAL,
  corridor_ms         REAL,
  polytopes           INTEGER,
  backend_success     INTEGER,
  backend_reason      TEXT,
  backend_ms          REAL,
  backend_iterations  INTEGER,
  backend_cost        REAL,
  backend_violation   REAL,
  success             INTEGER,
  collision           INTEGER,
  failure_stage       TEXT,
  failure_reason      TEXT,
  duration_s          REAL,
  jerk_integral       REAL,
  tracking_error_m    REAL,
  rpm3_mean           REAL,
  max_speed           REAL,
  max_thrust          REAL,
  min_clearance_m     REAL,
  line                TEXT NOT NULL,
  UNIQUE (experiment_id, map_uid, problem_index, frontend, backend, seed)
);
CREATE INDEX trials_filter ON trials(experiment_id, map_kind, frontend, backend);
CREATE INDEX trials_map ON trials(map_id, experiment_id);

-- artifacts_to_json of a trial, zlib-compressed.
CREATE TABLE trajectories (
  trial_id INTEGER PRIMARY KEY REFERENCES trials(id) ON DELETE CASCADE,
  raw_size INTEGER NOT NULL,
  data     BLOB NOT NULL
);

CREATE TABLE api_tokens (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,
  name    TEXT NOT NULL,
  sha256  TEXT NOT NULL UNIQUE,
  created TEXT NOT NULL
);
)sql"},
    // 2: the trial record's typed columns (trial_schema.hpp): every field of the record is a
    // column, generated from its field table, and the line's JSON copy is gone; objects
    // (resolved parameters) are interned in json_values. Version-1 rows are rebuilt from their
    // stored lines.
    {"", rebuild_trials_from_lines},
    // 3: tasks can fail alone (docs/server.md, "Task workers"): state 'failed' and the reason in
    // `error`. SQLite cannot change a CHECK constraint in place, so the table is rebuilt; trials
    // keep their task_id (same ids).
    {R"sql(
CREATE TABLE trial_tasks_v2 (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  experiment_id  INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  task_index     INTEGER NOT NULL,
  map_index      INTEGER NOT NULL,
  problem_index  INTEGER NOT NULL,
  frontend_index INTEGER NOT NULL,
  state          TEXT NOT NULL
                 CHECK (state IN ('queued','running','done','cancelled','failed')),
  attempts       INTEGER NOT NULL DEFAULT 0,
  lease_owner    TEXT,
  lease_expires  TEXT,
  error          TEXT,
  UNIQUE (experiment_id, task_index)
);
INSERT INTO trial_tasks_v2 (id, experiment_id, task_index, map_index, problem_index,
                            frontend_index, state, attempts, lease_owner, lease_expires)
  SELECT id, experiment_id, task_index, map_index, problem_index, frontend_index, state,
         attempts, lease_owner, lease_expires FROM trial_tasks;
DROP TABLE trial_tasks;
ALTER TABLE trial_tasks_v2 RENAME TO trial_tasks;
CREATE INDEX trial_tasks_state ON trial_tasks(state, experiment_id, task_index);
)sql"},
    // 4: each experiment keeps its trial count (a trigger on trials, ensure_trial_schema), so
    // reading an experiment's progress does not count a million trials.
    {R"sql(
ALTER TABLE experiments ADD COLUMN trial_count INTEGER NOT NULL DEFAULT 0;
UPDATE experiments SET trial_count = (SELECT COUNT(*) FROM trials t WHERE t.experiment_id = experiments.id);
)sql"},
    // 5: tuning studies (docs/tuning.md, db/include/mpbench/db/studies.hpp): the canonical request
    // and status of each, and per judged parameter set its experiment and objective.
    {R"sql(
CREATE TABLE studies (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  name        TEXT NOT NULL,
  request     TEXT NOT NULL,
  status      TEXT NOT NULL CHECK (status IN ('queued','running','done','failed','cancelled')),
  owner       TEXT NOT NULL DEFAULT '',
  created     TEXT NOT NULL,
  started     TEXT,
  finished    TEXT,
  error       TEXT,
  n_trials    INTEGER NOT NULL,
  importances TEXT NOT NULL DEFAULT '{}'
);
CREATE TABLE study_trials (
  study_id      INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  role          TEXT NOT NULL CHECK (role IN ('search','held_out_start','held_out_tuned')),
  number        INTEGER NOT NULL,
  params        TEXT NOT NULL,
  experiment_id INTEGER REFERENCES experiments(id) ON DELETE SET NULL,
  state         TEXT NOT NULL CHECK (state IN ('running','done','failed')),
  value         REAL,
  trials        INTEGER NOT NULL DEFAULT 0,
  successes     INTEGER NOT NULL DEFAULT 0,
  cost          REAL,
  error         TEXT,
  PRIMARY KEY (study_id, role, number)
);
CREATE INDEX study_trials_experiment ON study_trials(experiment_id);
)sql"},
    // 6: answers computed from an experiment's trials (summary, plot aggregates), kept with the
    // results version they were computed at (result_cache.hpp), so a fresh server does not read
    // a million trials again to show an experiment nobody added a trial to.
    {R"sql(
CREATE TABLE experiment_results_cache (
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  key           TEXT NOT NULL,
  version       TEXT NOT NULL,
  body          TEXT NOT NULL,
  UNIQUE (experiment_id, key)
);
)sql"},
};

bool has_table(Connection& c, const char* name) {
  Statement st(c, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?");
  st.bind(1, name);
  return st.step();
}

}  // namespace

int latest_schema_version() {
  return static_cast<int>(kMigrations.size());
}

int schema_version(Connection& c) {
  if (!has_table(c, "schema_version")) return 0;
  Statement st(c, "SELECT COALESCE(MAX(version), 0) FROM schema_version");
  st.step();
  return static_cast<int>(st.int64(0));
}

int migrate(Connection& c) {
  return migrate_to(c, latest_schema_version());
}

int migrate_to(Connection& c, int target) {
  // A migration may rebuild a table that others reference: with foreign keys on, dropping it
  // would cascade. SQLite ignores this pragma inside a transaction, so it is set around them.
  c.exec("PRAGMA foreign_keys=OFF");
  struct KeysBackOn {
    Connection& c;
    ~KeysBackOn() {
      try {
        c.exec("PRAGMA foreign_keys=ON");
      } catch (const DbError&) {
        // The connection is unusable anyway; the error that got us here is the one to report.
      }
    }
  } keys_back_on{c};
  {
    Transaction tx(c);
    c.exec(
        "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER PRIMARY KEY, "
        "applied TEXT NOT NULL)");
    tx.commit();
  }
  int ran = 0;
  for (;;) {
    // Re-read inside the transaction: another process may be migrating the same file.
    Transaction tx(c);
    const int current = schema_version(c);
    if (current > latest_schema_version())
      throw DbError("database schema version " + std::to_string(current) +
                    " is newer than this build's " + std::to_string(latest_schema_version()));
    if (current >= target) break;
    const Migration& m = kMigrations[static_cast<size_t>(current)];
    if (m.run)
      m.run(c);
    else
      c.exec(m.sql);
    Statement st(c, "INSERT INTO schema_version (version, applied) VALUES (?, ?)");
    st.bind_all(current + 1, now_iso()).run();
    tx.commit();
    ++ran;
  }
  if (target == latest_schema_version()) {
    Transaction tx(c);
    ensure_trial_schema(c);
    tx.commit();
  }
  return ran;
}

}  // namespace mpb::db

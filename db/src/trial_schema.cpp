#include "mpbench/db/trial_schema.hpp"

#include <set>

namespace mpb::db {
namespace {

// Identity columns: the unique key that makes imports idempotent.
constexpr const char* kIdentity = "experiment_id, map_uid, problem_index, frontend, backend, seed";

// The Table II metrics (role `mean`), in table order: the summary's covering index holds them.
std::string mean_columns() {
  std::string out;
  for (const auto& f : trial_fields())
    if (f.role == FieldRole::mean) out += ", " + std::string(f.name);
  return out;
}

// The indexes the queries need (trials.cpp, summary.cpp, recommend.cpp, ecs_scatter.cpp). The
// aggregates read covering indexes only, so a summary of a million trials never touches the
// table's rows. The summary index follows the field table: a new `mean` field is in it.
const std::vector<std::pair<std::string, std::string>>& trial_indexes() {
  static const std::vector<std::pair<std::string, std::string>> indexes = {
      // Keyset pages and the per-experiment version: WHERE experiment_id = ? AND id > ?.
      {"trials_experiment", "trials(experiment_id, id)"},
      // Tables I and II: GROUP BY map_kind, frontend, backend of one experiment (and the
      // trials filters on those columns). Its tail covers the plots' reads of one pair: the
      // paired comparison's problem identity and every plot metric (paired_comparison.cpp).
      {"trials_summary",
       "trials(experiment_id, map_kind, frontend, backend, success, frontend_success, "
       "frontend_ms, corridor_ms, backend_ms" +
           mean_columns() + ", frontend_roundtrip_ms, map_id, problem_index, map_uid)"},
      // Failures: the unsuccessful trials of one experiment by stage and reason.
      {"trials_failures",
       "trials(experiment_id, success, failure_stage, failure_reason, frontend, backend)"},
      // ECS scatter and recommendations: per (map, pair), over all trials or one experiment's.
      {"trials_map_pairs",
       "trials(map_id, frontend, backend, success, collision, frontend_ms, corridor_ms, "
       "backend_ms, duration_s, jerk_integral)"},
      // (and one map's trials of an experiment: the viewer's list)
      {"trials_experiment_map_pairs", "trials(experiment_id, map_id, frontend, backend, success)"},
  };
  return indexes;
}

std::string sql_type(ColumnKind kind) {
  switch (kind) {
    case ColumnKind::text:
      return "TEXT";
    case ColumnKind::real:
      return "REAL";
    case ColumnKind::integer:
    case ColumnKind::boolean:
    case ColumnKind::json:  // the json_values row id
      return "INTEGER";
  }
  return "TEXT";
}

// Fields whose C++ type cannot be null are NOT NULL with a neutral default, so a column added
// to a filled table has a value in every old row.
bool nullable(const FlatColumn& column) {
  return std::visit(
      [](auto p) {
        using T = std::remove_reference_t<decltype(std::declval<TrialRecord>().*p)>;
        return !(std::is_same_v<T, Text> || std::is_same_v<T, Int> || std::is_same_v<T, Bool>);
      },
      trial_fields()[column.field].member);
}

std::string column_ddl(const FlatColumn& column, const std::string& name) {
  std::string ddl = name + " " + sql_type(column.kind);
  if (column.kind == ColumnKind::json) return ddl + " REFERENCES json_values(id)";
  if (!nullable(column))
    ddl += column.kind == ColumnKind::text ? " NOT NULL DEFAULT ''" : " NOT NULL DEFAULT 0";
  return ddl;
}

std::set<std::string> existing_columns(Connection& c, const std::string& table) {
  std::set<std::string> out;
  Statement st(c, "SELECT name FROM pragma_table_info(?)");
  st.bind(1, table);
  while (st.step()) out.insert(st.text(0));
  return out;
}

}  // namespace

const std::vector<TrialSqlColumn>& trial_sql_columns() {
  static const std::vector<TrialSqlColumn> columns = [] {
    std::vector<TrialSqlColumn> out;
    for (const auto& f : flat_columns()) {
      const std::string name = f.kind == ColumnKind::json ? f.name + "_id" : f.name;
      out.push_back({&f, name, column_ddl(f, name)});
    }
    return out;
  }();
  return columns;
}

std::string create_trials_sql(const std::string& table) {
  std::string sql = "CREATE TABLE " + table +
                    " (\n  id INTEGER PRIMARY KEY AUTOINCREMENT,\n"
                    "  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE "
                    "CASCADE,\n"
                    "  task_id INTEGER REFERENCES trial_tasks(id) ON DELETE SET NULL,\n"
                    "  map_id INTEGER REFERENCES maps(id)";
  for (const auto& c : trial_sql_columns()) sql += ",\n  " + c.ddl;
  return sql + ",\n  UNIQUE (" + kIdentity + ")\n)";
}

void ensure_trial_schema(Connection& c) {
  c.exec(
      "CREATE TABLE IF NOT EXISTS json_values (id INTEGER PRIMARY KEY, text TEXT NOT NULL "
      "UNIQUE)");
  const auto have = existing_columns(c, "trials");
  for (const auto& col : trial_sql_columns())
    if (!have.count(col.name)) c.exec("ALTER TABLE trials ADD COLUMN " + col.ddl);
  // Progress without counting: experiments.trial_count follows the inserts (trials are deleted
  // only with their experiment).
  c.exec(
      "CREATE TRIGGER IF NOT EXISTS trials_count AFTER INSERT ON trials BEGIN UPDATE experiments "
      "SET trial_count = trial_count + 1 WHERE id = NEW.experiment_id; END");
  for (const char* gone : {"trials_filter", "trials_map"})  // covered by the indexes below
    c.exec(std::string("DROP INDEX IF EXISTS ") + gone);
  for (const auto& [name, on] : trial_indexes()) {
    // An index whose definition changed (a `mean` field added) is rebuilt. The read of its
    // definition is finished first: SQLite refuses to drop an index while a statement reads
    // the schema ("database table is locked").
    const std::string wanted = "CREATE INDEX " + name + " ON " + on;
    {
      Statement st(c, "SELECT sql FROM sqlite_master WHERE type = 'index' AND name = ?");
      st.bind(1, name);
      if (st.step() && st.text(0) == wanted) continue;
    }
    c.exec("DROP INDEX IF EXISTS " + name);
    c.exec(wanted);
  }
}

void drop_trial_indexes(Connection& c) {
  c.exec("DROP TRIGGER IF EXISTS trials_count");
  for (const auto& index : trial_indexes()) c.exec("DROP INDEX IF EXISTS " + index.first);
}

void rebuild_trials_from_lines(Connection& c) {
  c.exec(
      "CREATE TABLE IF NOT EXISTS json_values (id INTEGER PRIMARY KEY, text TEXT NOT NULL "
      "UNIQUE)");
  const auto old = existing_columns(c, "trials");
  const auto& fields = trial_fields();
  // Objects first: each distinct value once.
  for (const auto& col : trial_sql_columns()) {
    if (col.flat->kind != ColumnKind::json) continue;
    const std::string path = "'$." + col.flat->name + "'";
    c.exec("INSERT OR IGNORE INTO json_values (text) SELECT DISTINCT json_extract(line, " + path +
           ") FROM trials WHERE json_type(line, " + path + ") = 'object'");
  }
  std::string names = "id, experiment_id, task_id, map_id", values = names;
  for (const auto& col : trial_sql_columns()) {
    const FlatColumn& f = *col.flat;
    const std::string field(fields[f.field].name);
    std::string path = "'$." + field;
    if (f.component >= 0) {
      const bool point = f.name.size() == field.size() + 2;  // name_x, name_y, name_z
      static const char* const kEcs[] = {"density", "clutter", "structure"};
      if (point)
        path.append("[").append(std::to_string(f.component)).append("]");
      else
        path.append(".").append(kEcs[f.component]);
    }
    path += "'";
    std::string value;
    if (f.kind == ColumnKind::json)
      value = "(SELECT v.id FROM json_values v WHERE v.text = json_extract(line, " + path + "))";
    else if (old.count(col.name))  // a typed column of version 1 (identity values were filled)
      value = col.name;
    else
      value = "json_extract(line, " + path + ")";
    if (!nullable(f)) value = "COALESCE(" + value + (f.kind == ColumnKind::text ? ", '')" : ", 0)");
    names += ", " + col.name;
    values += ", " + value;
  }
  c.exec(create_trials_sql("trials_rebuilt"));
  c.exec("INSERT INTO trials_rebuilt (" + names + ") SELECT " + values + " FROM trials");
  c.exec("DROP TABLE trials");
  c.exec("ALTER TABLE trials_rebuilt RENAME TO trials");
}

}  // namespace mpb::db

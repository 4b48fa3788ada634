#include "mpbench/db/trials.hpp"

#include "mpbench/db/compress.hpp"
#include "mpbench/db/trial_filter_sql.hpp"
#include "mpbench/db/trial_schema.hpp"

namespace mpb::db {

namespace {

std::string insert_sql() {
  std::string cols = "experiment_id, task_id, map_id", marks = "?,?,?";
  for (const auto& c : trial_sql_columns()) {
    cols += ", " + c.name;
    marks += ",?";
  }
  return "INSERT OR IGNORE INTO trials (" + cols + ") VALUES (" + marks + ")";
}

// SELECT of the stored trial: id, experiment_id, map_id, then every flat column in order (JSON
// values joined back from json_values).
const std::string& select_sql() {
  static const std::string sql = [] {
    std::string cols = "SELECT t.id, t.experiment_id, t.map_id", joins;
    int j = 0;
    for (const auto& c : trial_sql_columns()) {
      if (c.flat->kind == ColumnKind::json) {
        std::string alias(1, 'j');
        alias += std::to_string(j++);
        cols += ", " + alias + ".text";
        joins += " LEFT JOIN json_values " + alias + " ON " + alias + ".id = t." + c.name;
      } else {
        cols += ", t." + c.name;
      }
    }
    return cols + " FROM trials t" + joins;
  }();
  return sql;
}

StoredTrial read_trial(Statement& st) {
  StoredTrial t;
  t.id = st.int64(0);
  t.experiment_id = st.int64(1);
  t.map_id = st.opt_int64(2);
  const auto& columns = trial_sql_columns();
  for (size_t i = 0; i < columns.size(); ++i) {
    const int col = static_cast<int>(i) + 3;
    const FlatColumn& f = *columns[i].flat;
    FlatValue v;
    if (!st.is_null(col)) switch (f.kind) {
        case ColumnKind::text:
        case ColumnKind::json:
          v = st.text(col);
          break;
        case ColumnKind::integer:
          v = st.int64(col);
          break;
        case ColumnKind::real:
          v = st.real(col);
          break;
        case ColumnKind::boolean:
          v = st.int64(col) != 0;
          break;
      }
    set_flat_value(t.record, f, v);
  }
  return t;
}

// WHERE clause shared by list and count; parameters ?1..?7.
constexpr const char* kWhere =
    " WHERE t.experiment_id = ?1 AND (?2 = '' OR t.map_kind = ?2) AND (?3 = '' OR t.frontend = ?3) "
    "AND (?4 = '' OR t.backend = ?4) AND (?5 IS NULL OR t.success = ?5) AND t.id > ?6 "
    "AND (?7 IS NULL OR t.map_id = ?7)";

void bind_filter(Statement& st, int64_t experiment_id, const TrialFilter& f) {
  st.bind(1, experiment_id).bind(2, f.map_kind).bind(3, f.frontend).bind(4, f.backend);
  st.bind(5, f.success).bind(6, f.after).bind(7, f.map_id);
}

}  // namespace

nlohmann::json to_api_json(const StoredTrial& t) {
  nlohmann::json j = to_json(t.record);
  j["id"] = t.id;
  j["experiment_id"] = t.experiment_id;
  j["map_id"] = t.map_id ? nlohmann::json(*t.map_id) : nlohmann::json(nullptr);
  return j;
}

TrialInserter::TrialInserter(Connection& c)
    : c_(c),
      insert_(c, insert_sql()),
      intern_(c, "INSERT OR IGNORE INTO json_values (text) VALUES (?)"),
      find_json_(c, "SELECT id FROM json_values WHERE text = ?") {}

int64_t TrialInserter::intern(const std::string& text) {
  if (auto it = json_ids_.find(text); it != json_ids_.end()) return it->second;
  intern_.reset();
  intern_.bind(1, text).run();
  int64_t id;
  if (c_.changes() > 0) {
    id = c_.last_insert_id();
  } else {
    find_json_.reset();
    find_json_.bind(1, text);
    find_json_.step();
    id = find_json_.int64(0);
  }
  if (json_ids_.size() > 100000) json_ids_.clear();  // bounded; misses are a lookup, not a bug
  json_ids_.emplace(text, id);
  return id;
}

int64_t TrialInserter::object_id(size_t column, const nlohmann::json& value) {
  // Consecutive trials repeat the same few objects (a pair's parameters, a map's): comparing
  // with the last ones seen is cheaper than writing the object out again.
  auto& recent = recent_objects_[column];
  for (const auto& [seen, id] : recent)
    if (seen == value) return id;
  const int64_t id = intern(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (recent.size() >= 8) recent.erase(recent.begin());
  recent.emplace_back(value, id);
  return id;
}

std::optional<int64_t> TrialInserter::insert(int64_t experiment_id, std::optional<int64_t> task_id,
                                             std::optional<int64_t> map_row_id,
                                             const TrialRecord& r) {
  insert_.reset();
  insert_.bind(1, experiment_id).bind(2, task_id).bind(3, map_row_id);
  int i = 4;
  for (const auto& col : trial_sql_columns()) {
    if (col.flat->kind == ColumnKind::json) {
      const Object& o = r.*std::get<Object TrialRecord::*>(trial_fields()[col.flat->field].member);
      if (o.is_null())
        insert_.bind_null(i);
      else
        insert_.bind(i, object_id(static_cast<size_t>(i), o));
      ++i;
      continue;
    }
    const FlatValue v = flat_value(r, *col.flat);
    if (std::holds_alternative<std::monostate>(v))
      insert_.bind_null(i);
    else if (auto b = std::get_if<bool>(&v))
      insert_.bind(i, *b);
    else if (auto n = std::get_if<int64_t>(&v))
      insert_.bind(i, *n);
    else if (auto d = std::get_if<double>(&v))
      insert_.bind(i, *d);
    else
      insert_.bind(i, std::get<std::string>(v));
    ++i;
  }
  insert_.run();
  if (c_.changes() == 0) return std::nullopt;
  return c_.last_insert_id();
}

std::optional<int64_t> insert_trial(Connection& c, int64_t experiment_id,
                                    std::optional<int64_t> task_id,
                                    std::optional<int64_t> map_row_id, const TrialRecord& r) {
  return TrialInserter(c).insert(experiment_id, task_id, map_row_id, r);
}

std::optional<StoredTrial> get_trial(Connection& c, int64_t trial_id) {
  Statement st(c, select_sql() + " WHERE t.id = ?");
  st.bind(1, trial_id);
  if (!st.step()) return std::nullopt;
  return read_trial(st);
}

std::vector<StoredTrial> list_trials(Connection& c, int64_t experiment_id, const TrialFilter& f) {
  // The page's ids first, from an index alone (an OFFSET skips index entries, not joined rows),
  // then those rows.
  // One map's trials (the viewer's list) are found through trials_experiment_map_pairs and
  // sorted (a map has tens of them): the filter's present terms only, so the index serves the
  // map id, and `+id` keeps the planner from walking the experiment's ids instead, which reads
  // every trial of the experiment until the page is full (0.15 s CPU at 1,000,000 trials).
  // Without a map, walking the ids in order is what fills a page soonest.
  if (f.map_id) {
    Statement st(c, select_sql() + " WHERE t.id IN (SELECT id FROM trials" + trial_filter_where(f) +
                        " AND +id > ?7 ORDER BY +id LIMIT ?8 OFFSET ?9) ORDER BY t.id");
    bind_trial_filter(st, experiment_id, f);
    st.bind(7, f.after).bind(8, f.limit).bind(9, f.offset);
    std::vector<StoredTrial> out;
    while (st.step()) out.push_back(read_trial(st));
    return out;
  }
  Statement st(c, select_sql() + " WHERE t.id IN (SELECT t.id FROM trials t" + kWhere +
                      " ORDER BY t.id LIMIT ?8 OFFSET ?9) ORDER BY t.id");
  bind_filter(st, experiment_id, f);
  st.bind(8, f.limit).bind(9, f.offset);
  std::vector<StoredTrial> out;
  while (st.step()) out.push_back(read_trial(st));
  return out;
}

int64_t count_trials_matching(Connection& c, int64_t experiment_id, const TrialFilter& f) {
  const bool everything = f.map_kind.empty() && f.frontend.empty() && f.backend.empty() &&
                          !f.success && !f.map_id && f.after == 0;
  if (everything) {  // the experiment's own count (a trigger keeps it), not a scan
    Statement n(c, "SELECT trial_count FROM experiments WHERE id = ?");
    n.bind(1, experiment_id);
    return n.step() ? n.int64(0) : 0;
  }
  // Only the filter's own conditions (trial_filter_sql.hpp): a term like "(?2 = '' OR map_kind =
  // ?2)" names a column whatever ?2 is, so no index covers the query and the count reads every
  // row of the experiment (0.3 s for 1,000,000 trials); with the present terms only, a covering
  // index (trials_summary or trials_experiment_map_pairs) holds every column.
  std::string sql = "SELECT COUNT(*) FROM trials" + trial_filter_where(f);
  if (f.after != 0) sql += " AND id > ?7";
  Statement st(c, sql);
  bind_trial_filter(st, experiment_id, f);
  if (f.after != 0) st.bind(7, f.after);
  st.step();
  return st.int64(0);
}

std::string results_version(Connection& c) {
  Statement st(c,
               "SELECT (SELECT COALESCE(MAX(seq), 0) FROM sqlite_sequence WHERE name = 'trials'), "
               "(SELECT COALESCE(MAX(seq), 0) FROM sqlite_sequence WHERE name = 'experiments'), "
               "(SELECT COUNT(*) FROM experiments)");
  st.step();
  return std::to_string(st.int64(0)) + ":" + std::to_string(st.int64(1)) + ":" +
         std::to_string(st.int64(2));
}

std::string experiment_results_version(Connection& c, int64_t experiment_id) {
  Statement st(c,
               "SELECT (SELECT COUNT(*) FROM experiments WHERE id = ?1), "
               "(SELECT COALESCE(MAX(id), 0) FROM trials WHERE experiment_id = ?1)");
  st.bind(1, experiment_id);
  st.step();
  return std::to_string(experiment_id) + ":" + std::to_string(st.int64(0)) + ":" +
         std::to_string(st.int64(1));
}

void put_trajectory(Connection& c, int64_t trial_id, const nlohmann::json& artifacts) {
  const std::string raw = artifacts.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  Statement st(c, "INSERT OR REPLACE INTO trajectories (trial_id, raw_size, data) VALUES (?,?,?)");
  st.bind(1, trial_id).bind(2, static_cast<int64_t>(raw.size())).bind_blob(3, deflate_bytes(raw));
  st.run();
}

std::optional<nlohmann::json> get_trajectory(Connection& c, int64_t trial_id) {
  Statement st(c, "SELECT raw_size, data FROM trajectories WHERE trial_id = ?");
  st.bind(1, trial_id);
  if (!st.step()) return std::nullopt;
  return nlohmann::json::parse(inflate_bytes(st.blob(1), static_cast<size_t>(st.int64(0))));
}

}  // namespace mpb::db

#include "mpbench/db/trials.hpp"

#include "mpbench/db/compress.hpp"

namespace mpb::db {

const std::vector<TrialColumn>& trial_columns() {
  using T = ColumnType;
  static const std::vector<TrialColumn> columns = {
      {"task_index", T::integer},
      {"backend_index", T::integer},
      {"map_index", T::integer},
      {"map_kind", T::text},
      {"map_seed", T::integer},
      {"problem_index", T::integer},
      {"frontend", T::text},
      {"backend", T::text},
      {"seed", T::integer},
      {"frontend_success", T::boolean},
      {"frontend_reason", T::text},
      {"frontend_ms", T::real},
      {"frontend_length_m", T::real},
      {"frontend_expansions", T::integer},
      {"frontend_duration_s", T::real},
      {"corridor_ms", T::real},
      {"polytopes", T::integer},
      {"backend_success", T::boolean},
      {"backend_reason", T::text},
      {"backend_ms", T::real},
      {"backend_iterations", T::integer},
      {"backend_cost", T::real},
      {"backend_violation", T::real},
      {"success", T::boolean},
      {"collision", T::boolean},
      {"failure_stage", T::text},
      {"failure_reason", T::text},
      {"duration_s", T::real},
      {"jerk_integral", T::real},
      {"tracking_error_m", T::real},
      {"rpm3_mean", T::real},
      {"max_speed", T::real},
      {"max_thrust", T::real},
      {"min_clearance_m", T::real},
  };
  return columns;
}

namespace {

// Identity columns may not be NULL; a line without them gets a neutral value so the unique
// constraint still applies.
bool is_identity(const std::string& name) {
  return name == "problem_index" || name == "frontend" || name == "backend" || name == "seed";
}

void bind_value(Statement& st, int i, const TrialColumn& col, const nlohmann::json& line) {
  auto it = line.find(col.name);
  const bool missing = it == line.end() || it->is_null();
  if (missing) {
    if (!is_identity(col.name)) {
      st.bind_null(i);
    } else if (col.type == ColumnType::text) {
      st.bind(i, "");
    } else {
      st.bind(i, int64_t{0});
    }
    return;
  }
  const auto& v = *it;
  switch (col.type) {
    case ColumnType::text:
      st.bind(i, v.is_string() ? v.get<std::string>() : v.dump());
      break;
    case ColumnType::real:
      if (v.is_number())
        st.bind(i, v.get<double>());
      else
        st.bind_null(i);
      break;
    case ColumnType::integer:
      if (v.is_number_integer())
        st.bind(i, v.get<int64_t>());
      else if (v.is_number_unsigned())
        st.bind(i, static_cast<int64_t>(v.get<uint64_t>()));
      else if (v.is_number())
        st.bind(i, static_cast<int64_t>(v.get<double>()));
      else
        st.bind_null(i);
      break;
    case ColumnType::boolean:
      if (v.is_boolean())
        st.bind(i, v.get<bool>());
      else if (v.is_number())
        st.bind(i, v.get<double>() != 0);
      else
        st.bind_null(i);
      break;
  }
}

std::string insert_sql() {
  std::string cols = "experiment_id, task_id, map_id, map_uid, line", marks = "?,?,?,?,?";
  for (const auto& c : trial_columns()) {
    cols += std::string(", ") + c.name;
    marks += ",?";
  }
  return "INSERT OR IGNORE INTO trials (" + cols + ") VALUES (" + marks + ")";
}

nlohmann::json to_api(Statement& st) {
  // Columns: id, experiment_id, map_id, map_uid, line.
  nlohmann::json j = nlohmann::json::parse(st.text(4), nullptr, false);
  if (!j.is_object()) j = nlohmann::json::object();
  j["id"] = st.int64(0);
  j["experiment_id"] = st.int64(1);
  j["map_id"] = st.is_null(2) ? nlohmann::json(nullptr) : nlohmann::json(st.int64(2));
  j["map_uid"] = st.text(3);
  return j;
}

// WHERE clause shared by list and count; parameters ?1..?7.
constexpr const char* kWhere =
    " WHERE experiment_id = ?1 AND (?2 = '' OR map_kind = ?2) AND (?3 = '' OR frontend = ?3) "
    "AND (?4 = '' OR backend = ?4) AND (?5 IS NULL OR success = ?5) AND id > ?6 "
    "AND (?7 IS NULL OR map_id = ?7)";

void bind_filter(Statement& st, int64_t experiment_id, const TrialFilter& f) {
  st.bind(1, experiment_id).bind(2, f.map_kind).bind(3, f.frontend).bind(4, f.backend);
  st.bind(5, f.success).bind(6, f.after).bind(7, f.map_id);
}

}  // namespace

std::string map_uid_of(const nlohmann::json& line) {
  for (const char* key : {"map_uid", "map_id"})
    if (auto it = line.find(key); it != line.end() && !it->is_null())
      return it->is_string() ? it->get<std::string>() : it->dump();
  return "";
}

std::vector<nlohmann::json> trial_lines(Connection& c, int64_t experiment_id,
                                        const TrialFilter& f) {
  Statement st(c, std::string("SELECT line FROM trials") + kWhere + " ORDER BY id");
  bind_filter(st, experiment_id, f);
  std::vector<nlohmann::json> out;
  while (st.step()) out.push_back(nlohmann::json::parse(st.text(0), nullptr, false));
  return out;
}

std::optional<int64_t> insert_trial(Connection& c, int64_t experiment_id,
                                    std::optional<int64_t> task_id,
                                    std::optional<int64_t> map_row_id, const nlohmann::json& line) {
  Statement st(c, insert_sql());
  const std::string uid = map_uid_of(line);
  st.bind(1, experiment_id).bind(2, task_id).bind(3, map_row_id).bind(4, uid);
  st.bind(5, line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  int i = 6;
  for (const auto& col : trial_columns()) bind_value(st, i++, col, line);
  st.run();
  if (c.changes() == 0) return std::nullopt;
  return c.last_insert_id();
}

std::optional<nlohmann::json> get_trial(Connection& c, int64_t trial_id) {
  Statement st(c, "SELECT id, experiment_id, map_id, map_uid, line FROM trials WHERE id = ?");
  st.bind(1, trial_id);
  if (!st.step()) return std::nullopt;
  return to_api(st);
}

std::vector<nlohmann::json> list_trials(Connection& c, int64_t experiment_id,
                                        const TrialFilter& f) {
  Statement st(c, std::string("SELECT id, experiment_id, map_id, map_uid, line FROM trials") +
                      kWhere + " ORDER BY id LIMIT ?8 OFFSET ?9");
  bind_filter(st, experiment_id, f);
  st.bind(8, f.limit).bind(9, f.offset);
  std::vector<nlohmann::json> out;
  while (st.step()) out.push_back(to_api(st));
  return out;
}

int64_t count_trials_matching(Connection& c, int64_t experiment_id, const TrialFilter& f) {
  Statement st(c, std::string("SELECT COUNT(*) FROM trials") + kWhere);
  bind_filter(st, experiment_id, f);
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

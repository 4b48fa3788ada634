#include "mpbench/db/experiments.hpp"

namespace mpb::db {

namespace {

constexpr const char* kSelectExperiments =
    "SELECT e.id, e.name, e.spec, e.status, e.owner, e.created, e.started, e.finished, e.error, "
    "e.total_trials, e.trial_count "
    "FROM experiments e ";

ExperimentRow read_experiment_row(Statement& st) {
  ExperimentRow e;
  e.id = st.int64(0);
  e.name = st.text(1);
  e.spec = nlohmann::json::parse(st.text(2), nullptr, false);
  if (e.spec.is_discarded()) e.spec = nlohmann::json::object();
  e.status = st.text(3);
  e.owner = st.text(4);
  e.created = st.text(5);
  e.started = st.opt_text(6);
  e.finished = st.opt_text(7);
  e.error = st.opt_text(8);
  e.total_trials = st.int64(9);
  e.done_trials = st.int64(10);
  return e;
}

}  // namespace

bool is_final_status(const std::string& s) {
  return s == "done" || s == "failed" || s == "cancelled";
}

int64_t insert_experiment(Connection& c, ExperimentRow& e) {
  if (e.created.empty()) e.created = now_iso();
  Statement st(c,
               "INSERT INTO experiments (name, spec, status, owner, created, started, finished, "
               "error, total_trials) VALUES (?,?,?,?,?,?,?,?,?)");
  st.bind_all(e.name, e.spec.dump(), e.status, e.owner, e.created, e.started, e.finished, e.error,
              e.total_trials)
      .run();
  e.id = c.last_insert_id();
  return e.id;
}

std::optional<ExperimentRow> get_experiment(Connection& c, int64_t id) {
  Statement st(c, std::string(kSelectExperiments) + "WHERE e.id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_experiment_row(st);
}

bool experiment_exists(Connection& c, int64_t id) {
  Statement st(c, "SELECT 1 FROM experiments WHERE id = ?");
  st.bind(1, id);
  return st.step();
}

std::vector<ExperimentRow> list_experiments(Connection& c) {
  Statement st(c, std::string(kSelectExperiments) + "ORDER BY e.id DESC");
  std::vector<ExperimentRow> out;
  while (st.step()) out.push_back(read_experiment_row(st));
  return out;
}

std::optional<int64_t> find_experiment_id(Connection& c, const std::string& name) {
  Statement st(c, "SELECT id FROM experiments WHERE name = ? ORDER BY id DESC LIMIT 1");
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  return st.int64(0);
}

void set_experiment_status(Connection& c, int64_t id, const std::string& status,
                           const std::optional<std::string>& error) {
  const std::string now = now_iso();
  // started is set once, on the first transition away from queued; finished on a final status.
  Statement st(c,
               "UPDATE experiments SET status = ?1, error = COALESCE(?2, error), "
               "started = CASE WHEN started IS NULL AND ?1 <> 'queued' THEN ?3 ELSE started END, "
               "finished = CASE WHEN ?1 IN ('done','failed','cancelled') THEN ?3 ELSE NULL END "
               "WHERE id = ?4");
  st.bind(1, status).bind(2, error).bind(3, now).bind(4, id).run();
}

void set_total_trials(Connection& c, int64_t id, int64_t total) {
  Statement st(c, "UPDATE experiments SET total_trials = ? WHERE id = ?");
  st.bind_all(total, id).run();
}

bool delete_experiment(Connection& c, int64_t id) {
  Statement st(c, "DELETE FROM experiments WHERE id = ?");
  st.bind(1, id).run();
  return c.changes() > 0;
}

int64_t count_trials(Connection& c, int64_t experiment_id) {
  Statement st(c, "SELECT trial_count FROM experiments WHERE id = ?");
  st.bind(1, experiment_id);
  return st.step() ? st.int64(0) : 0;
}

nlohmann::json experiment_to_json(const ExperimentRow& e) {
  auto opt = [](const std::optional<std::string>& s) -> nlohmann::json {
    return s ? nlohmann::json(*s) : nlohmann::json(nullptr);
  };
  return {{"id", e.id},
          {"name", e.name},
          {"status", e.status},
          {"owner", e.owner},
          {"created", e.created},
          {"started", opt(e.started)},
          {"finished", opt(e.finished)},
          {"progress", {{"done", e.done_trials}, {"total", e.total_trials}}},
          {"spec", e.spec},
          {"error", opt(e.error)}};
}

void put_problem(Connection& c, int64_t experiment_id, const ProblemRow& p) {
  Statement st(c,
               "INSERT OR REPLACE INTO problems (experiment_id, map_id, map_index, problem_index, "
               "start_x, start_y, start_z, goal_x, goal_y, goal_z) VALUES (?,?,?,?,?,?,?,?,?,?)");
  st.bind_all(experiment_id, p.map_id, p.map_index, p.problem_index, p.start[0], p.start[1],
              p.start[2], p.goal[0], p.goal[1], p.goal[2])
      .run();
}

std::vector<ProblemRow> list_problems(Connection& c, int64_t experiment_id) {
  Statement st(
      c,
      "SELECT map_id, map_index, problem_index, start_x, start_y, start_z, goal_x, goal_y, "
      "goal_z FROM problems WHERE experiment_id = ? ORDER BY map_index, problem_index");
  st.bind(1, experiment_id);
  std::vector<ProblemRow> out;
  while (st.step()) {
    ProblemRow p;
    p.map_id = st.int64(0);
    p.map_index = static_cast<int>(st.int64(1));
    p.problem_index = static_cast<int>(st.int64(2));
    for (int k = 0; k < 3; ++k) {
      p.start[k] = st.real(3 + k);
      p.goal[k] = st.real(6 + k);
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace mpb::db

#include "mpbench/db/studies.hpp"

namespace mpb::db {

namespace {

constexpr const char* kSelectStudies =
    "SELECT id, name, request, status, owner, created, started, finished, error, n_trials, "
    "importances FROM studies ";

nlohmann::json parse_or(const std::string& text, nlohmann::json fallback) {
  auto j = nlohmann::json::parse(text, nullptr, false);
  return j.is_discarded() ? fallback : j;
}

StudyRow read_study(Statement& st) {
  StudyRow s;
  s.id = st.int64(0);
  s.name = st.text(1);
  s.request = parse_or(st.text(2), nlohmann::json::object());
  s.status = st.text(3);
  s.owner = st.text(4);
  s.created = st.text(5);
  s.started = st.opt_text(6);
  s.finished = st.opt_text(7);
  s.error = st.opt_text(8);
  s.n_trials = static_cast<int>(st.int64(9));
  s.importances = parse_or(st.text(10), nlohmann::json::object());
  return s;
}

nlohmann::json opt_json(const std::optional<std::string>& s) {
  return s ? nlohmann::json(*s) : nlohmann::json(nullptr);
}

}  // namespace

int64_t insert_study(Connection& c, StudyRow& s) {
  if (s.created.empty()) s.created = now_iso();
  Statement st(c,
               "INSERT INTO studies (name, request, status, owner, created, n_trials, "
               "importances) VALUES (?,?,?,?,?,?,?)");
  st.bind_all(s.name, s.request.dump(), s.status, s.owner, s.created, s.n_trials,
              s.importances.dump())
      .run();
  s.id = c.last_insert_id();
  return s.id;
}

std::optional<StudyRow> get_study(Connection& c, int64_t id) {
  Statement st(c, std::string(kSelectStudies) + "WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_study(st);
}

std::vector<StudyRow> list_studies(Connection& c) {
  Statement st(c, std::string(kSelectStudies) + "ORDER BY id DESC");
  std::vector<StudyRow> out;
  while (st.step()) out.push_back(read_study(st));
  return out;
}

void set_study_status(Connection& c, int64_t id, const std::string& status,
                      const std::optional<std::string>& error) {
  Statement st(c,
               "UPDATE studies SET status = ?1, error = COALESCE(?2, error), "
               "started = CASE WHEN started IS NULL AND ?1 <> 'queued' THEN ?3 ELSE started END, "
               "finished = CASE WHEN ?1 IN ('done','failed','cancelled') THEN ?3 ELSE NULL END "
               "WHERE id = ?4");
  st.bind(1, status).bind(2, error).bind(3, now_iso()).bind(4, id).run();
}

void set_study_importances(Connection& c, int64_t id, const nlohmann::json& importances) {
  Statement st(c, "UPDATE studies SET importances = ? WHERE id = ?");
  st.bind_all(importances.dump(), id).run();
}

std::optional<StudyRow> lease_study(Connection& c) {
  Statement st(c, std::string(kSelectStudies) + "WHERE status = 'queued' ORDER BY id LIMIT 1");
  if (!st.step()) return std::nullopt;
  StudyRow s = read_study(st);
  set_study_status(c, s.id, "running");
  s.status = "running";
  return s;
}

int requeue_running_studies(Connection& c) {
  Statement st(c, "UPDATE studies SET status = 'queued' WHERE status = 'running'");
  st.run();
  return c.changes();
}

bool delete_study(Connection& c, int64_t id) {
  // Its experiments first (they cascade to their tasks and trials); the study's rows follow it.
  Statement ex(c,
               "DELETE FROM experiments WHERE id IN (SELECT experiment_id FROM study_trials "
               "WHERE study_id = ? AND experiment_id IS NOT NULL)");
  ex.bind(1, id).run();
  Statement st(c, "DELETE FROM studies WHERE id = ?");
  st.bind(1, id).run();
  return c.changes() > 0;
}

void put_study_trial(Connection& c, const StudyTrialRow& t) {
  Statement st(c,
               "INSERT OR REPLACE INTO study_trials (study_id, role, number, params, "
               "experiment_id, state, value, trials, successes, cost, error) "
               "VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  st.bind_all(t.study_id, t.role, t.number, t.params.dump(), t.experiment_id, t.state, t.value,
              t.trials, t.successes, t.cost, t.error)
      .run();
}

std::vector<StudyTrialRow> list_study_trials(Connection& c, int64_t study_id) {
  Statement st(c,
               "SELECT study_id, role, number, params, experiment_id, state, value, trials, "
               "successes, cost, error FROM study_trials WHERE study_id = ? "
               "ORDER BY role DESC, number");  // search rows first
  st.bind(1, study_id);
  std::vector<StudyTrialRow> out;
  while (st.step()) {
    StudyTrialRow t;
    t.study_id = st.int64(0);
    t.role = st.text(1);
    t.number = static_cast<int>(st.int64(2));
    t.params = parse_or(st.text(3), nlohmann::json::object());
    t.experiment_id = st.opt_int64(4);
    t.state = st.text(5);
    t.value = st.opt_real(6);
    t.trials = st.int64(7);
    t.successes = st.int64(8);
    t.cost = st.opt_real(9);
    t.error = st.opt_text(10);
    out.push_back(std::move(t));
  }
  return out;
}

StudyScore score_experiment(Connection& c, int64_t experiment_id, const std::string& frontend,
                            const std::string& backend, const std::string& cost) {
  const bool front = backend.empty();
  const std::string ok = front ? "frontend_success" : "success";
  const std::string ms = front ? "COALESCE(frontend_ms, 0)"
                               : "COALESCE(frontend_ms, 0) + COALESCE(corridor_ms, 0) + "
                                 "COALESCE(backend_ms, 0)";
  const std::string cost_sql = cost == "duration_s"
                                   ? "AVG(CASE WHEN " + ok + " = 1 THEN duration_s END)"
                                   : "AVG(" + ms + ")";
  // Front-end stage: one trial per task, the first back-end's (its front-end result is shared).
  const std::string where = front ? "AND COALESCE(backend_index, 0) = 0" : "AND backend = ?3";
  Statement st(c, "SELECT COUNT(*), COALESCE(SUM(" + ok + " = 1), 0), " + cost_sql +
                      " FROM trials WHERE experiment_id = ?1 AND frontend = ?2 " + where);
  st.bind(1, experiment_id).bind(2, frontend);
  if (!front) st.bind(3, backend);
  StudyScore s;
  if (st.step()) {
    s.trials = st.int64(0);
    s.successes = st.int64(1);
    s.cost = st.opt_real(2);
  }
  return s;
}

nlohmann::json study_to_json(const StudyRow& s) {
  return {{"id", s.id},
          {"name", s.name},
          {"status", s.status},
          {"owner", s.owner},
          {"created", s.created},
          {"started", opt_json(s.started)},
          {"finished", opt_json(s.finished)},
          {"error", opt_json(s.error)},
          {"n_trials", s.n_trials},
          {"request", s.request},
          {"importances", s.importances}};
}

nlohmann::json study_trial_to_json(const StudyTrialRow& t) {
  auto opt = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {
      {"number", t.number},       {"params", t.params},    {"experiment_id", opt(t.experiment_id)},
      {"state", t.state},         {"value", opt(t.value)}, {"trials", t.trials},
      {"successes", t.successes}, {"cost", opt(t.cost)},   {"error", opt(t.error)}};
}

}  // namespace mpb::db

#include "mpbench/db/tasks.hpp"

namespace mpb::db {

namespace {

constexpr const char* kTaskColumns =
    "id, experiment_id, task_index, map_index, problem_index, frontend_index, state, attempts, "
    "COALESCE(lease_owner, ''), COALESCE(error, '')";

TaskRow read_task_row(Statement& st) {
  TaskRow t;
  t.id = st.int64(0);
  t.experiment_id = st.int64(1);
  t.task_index = static_cast<int>(st.int64(2));
  t.map_index = static_cast<int>(st.int64(3));
  t.problem_index = static_cast<int>(st.int64(4));
  t.frontend_index = static_cast<int>(st.int64(5));
  t.state = st.text(6);
  t.attempts = static_cast<int>(st.int64(7));
  t.lease_owner = st.text(8);
  t.error = st.text(9);
  return t;
}

TaskCounts read_counts(Statement& st) {
  TaskCounts n;
  while (st.step()) {
    const std::string state = st.text(0);
    const int64_t k = st.int64(1);
    if (state == "queued")
      n.queued = k;
    else if (state == "running")
      n.running = k;
    else if (state == "done")
      n.done = k;
    else if (state == "cancelled")
      n.cancelled = k;
    else if (state == "failed")
      n.failed = k;
  }
  return n;
}

}  // namespace

void insert_tasks(Connection& c, int64_t experiment_id, const std::vector<TaskRow>& tasks) {
  Statement st(c,
               "INSERT INTO trial_tasks (experiment_id, task_index, map_index, problem_index, "
               "frontend_index, state) VALUES (?,?,?,?,?,'queued')");
  for (size_t i = 0; i < tasks.size(); ++i) {
    st.reset();
    st.bind_all(experiment_id, static_cast<int64_t>(i), tasks[i].map_index, tasks[i].problem_index,
                tasks[i].frontend_index)
        .run();
  }
}

std::optional<TaskRow> lease_task(Connection& c, const std::string& owner, int lease_seconds) {
  Statement st(
      c, std::string("UPDATE trial_tasks SET state = 'running', attempts = attempts + 1, "
                     "lease_owner = ?1, lease_expires = datetime('now', '+' || ?2 || ' seconds') "
                     "WHERE id = (SELECT id FROM trial_tasks WHERE state = 'queued' "
                     "ORDER BY experiment_id, task_index LIMIT 1) RETURNING ") +
             kTaskColumns);
  st.bind(1, owner).bind(2, lease_seconds);
  if (!st.step()) return std::nullopt;
  TaskRow t = read_task_row(st);
  st.run();  // finish the statement so the update is complete before commit
  return t;
}

bool complete_task(Connection& c, int64_t task_id, const std::string& owner) {
  Statement st(c,
               "UPDATE trial_tasks SET state = 'done', lease_owner = NULL, lease_expires = NULL "
               "WHERE id = ? AND state = 'running' AND lease_owner = ?");
  st.bind_all(task_id, owner).run();
  return c.changes() == 1;
}

bool fail_task(Connection& c, int64_t task_id, const std::string& owner,
               const std::string& reason) {
  Statement st(c,
               "UPDATE trial_tasks SET state = 'failed', error = ?3, lease_owner = NULL, "
               "lease_expires = NULL WHERE id = ?1 AND state = 'running' AND lease_owner = ?2");
  st.bind_all(task_id, owner, reason).run();
  return c.changes() == 1;
}

bool requeue_task(Connection& c, int64_t task_id, const std::string& owner,
                  const std::string& reason, bool count_attempt) {
  Statement st(c,
               "UPDATE trial_tasks SET state = 'queued', error = ?3, lease_owner = NULL, "
               "lease_expires = NULL, attempts = MAX(0, attempts - ?4) "
               "WHERE id = ?1 AND state = 'running' AND lease_owner = ?2");
  st.bind_all(task_id, owner, reason, int64_t{count_attempt ? 0 : 1}).run();
  return c.changes() == 1;
}

std::optional<TaskRow> first_failed_task(Connection& c, int64_t experiment_id) {
  Statement st(c, std::string("SELECT ") + kTaskColumns +
                      " FROM trial_tasks WHERE experiment_id = ? AND state = 'failed' "
                      "ORDER BY task_index LIMIT 1");
  st.bind(1, experiment_id);
  if (!st.step()) return std::nullopt;
  return read_task_row(st);
}

int requeue_running(Connection& c) {
  Statement st(c,
               "UPDATE trial_tasks SET state = 'queued', lease_owner = NULL, lease_expires = NULL "
               "WHERE state = 'running'");
  st.run();
  return c.changes();
}

int requeue_expired(Connection& c) {
  Statement st(c,
               "UPDATE trial_tasks SET state = 'queued', lease_owner = NULL, lease_expires = NULL "
               "WHERE state = 'running' AND lease_expires < datetime('now')");
  st.run();
  return c.changes();
}

int cancel_tasks(Connection& c, int64_t experiment_id) {
  Statement st(c,
               "UPDATE trial_tasks SET state = 'cancelled', lease_owner = NULL, "
               "lease_expires = NULL WHERE experiment_id = ? AND state IN ('queued','running')");
  st.bind(1, experiment_id).run();
  return c.changes();
}

TaskCounts count_tasks(Connection& c, int64_t experiment_id) {
  Statement st(c, "SELECT state, COUNT(*) FROM trial_tasks WHERE experiment_id = ? GROUP BY state");
  st.bind(1, experiment_id);
  return read_counts(st);
}

TaskCounts count_all_tasks(Connection& c) {
  Statement st(c, "SELECT state, COUNT(*) FROM trial_tasks GROUP BY state");
  return read_counts(st);
}

std::optional<TaskRow> get_task(Connection& c, int64_t task_id) {
  Statement st(c, std::string("SELECT ") + kTaskColumns + " FROM trial_tasks WHERE id = ?");
  st.bind(1, task_id);
  if (!st.step()) return std::nullopt;
  return read_task_row(st);
}

}  // namespace mpb::db

#include "mpbench/server/job_queue.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/stored_maps.hpp"
#include "mpbench/db/tasks.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/jsonl.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/trial.hpp"
#include "mpbench/server/api_error.hpp"
#include "task_process.hpp"
#include "task_protocol.hpp"

namespace mpb::server {

// One worker thread's process and what it is running (guarded by `mutex`, so cancel and stop see
// either the experiment set or the worker seeing their flag: task_process.hpp, arm()).
struct JobQueue::Worker {
  explicit Worker(std::vector<std::string> argv) : process(std::move(argv)) {}
  TaskProcess process;
  std::mutex mutex;
  int64_t experiment = 0;  // of the task in flight; 0: idle
  bool leased = false;     // holds a task that is `running` in the database (transition_mutex_)
};

// An experiment's spec as stored (sent to workers) and parsed (for its limits).
struct JobQueue::Job {
  nlohmann::json spec_json;
  std::shared_ptr<const ExperimentSpec> spec;
};

struct JobQueue::Lease {
  db::TaskRow task;
  std::string owner;
  Worker* worker = nullptr;  // whose lease it is
};

namespace {

// A spec naming stored map files may only use relative paths without "..": the server reads
// them from its working directory, and a remote user must not make it read files elsewhere.
std::optional<std::string> unsafe_file(const ExperimentSpec& spec) {
  for (size_t i = 0; i < spec.maps.size(); ++i) {
    std::vector<std::string> files = spec.maps[i].files;
    if (!spec.maps[i].real.source_file.empty()) files.push_back(spec.maps[i].real.source_file);
    for (const auto& f : files) {
      std::filesystem::path p(f);
      bool up = false;
      for (const auto& part : p)
        if (part == "..") up = true;
      if (p.is_absolute() || up)
        return "maps[" + std::to_string(i) + "]: '" + f + "' must be a relative path without '..'";
    }
  }
  return std::nullopt;
}

constexpr double kWallMarginS = 3600;

std::string task_name(const db::TaskRow& t, const ExperimentSpec* spec) {
  std::string frontend = std::to_string(t.frontend_index);
  if (spec && t.frontend_index >= 0 && t.frontend_index < static_cast<int>(spec->frontends.size()))
    frontend = spec->frontends[static_cast<size_t>(t.frontend_index)];
  return "task " + std::to_string(t.task_index) + " (map " + std::to_string(t.map_index) +
         ", problem " + std::to_string(t.problem_index) + ", " + frontend + ")";
}

}  // namespace

JobQueue::JobQueue(db::Database& db, EventHub& events, QueueOptions options)
    : db_(db), events_(events), options_(std::move(options)) {
  if (options_.workers <= 0)
    options_.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options_.tasks.attempts = std::max(1, options_.tasks.attempts);
}

JobQueue::~JobQueue() {
  stop();
}

void JobQueue::start() {
  // A worker process that died makes a write to its pipe fail with EPIPE, not kill the server.
  ::signal(SIGPIPE, SIG_IGN);
  {
    std::lock_guard<std::mutex> transition(transition_mutex_);
    db_.write([](db::Connection& c) { return db::requeue_running(c); });
    recount_locked();
  }
  stop_ = false;
  for (int i = 0; i < options_.workers; ++i)
    workers_.push_back(std::make_unique<Worker>(options_.worker_command));
  for (int i = 0; i < options_.workers; ++i)
    threads_.emplace_back([this, i] { worker_loop(*workers_[static_cast<size_t>(i)], i); });
}

void JobQueue::stop() {
  stop_ = true;
  wake_.notify_all();
  kill_running(0);
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
  workers_.clear();
}

JobQueue::Counts JobQueue::counts() const {
  std::lock_guard<std::mutex> lock(tally_mutex_);
  return tally_;
}

int JobQueue::planning() const {
  int n = 0;
  for (const auto& w : workers_) n += w->process.planning();
  return n;
}

void JobQueue::recount(bool now) {
  const int64_t ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                         std::chrono::steady_clock::now().time_since_epoch())
                         .count();
  int64_t last = counted_at_ms_.load();
  if (!now && ms - last < 1000) return;
  if (!counted_at_ms_.compare_exchange_strong(last, ms) && !now) return;  // another thread does
  std::lock_guard<std::mutex> transition(transition_mutex_);
  recount_locked();
}

void JobQueue::recount_locked() {
  const auto n = db_.read([](db::Connection& c) { return db::count_all_tasks(c); });
  std::lock_guard<std::mutex> lock(tally_mutex_);
  tally_.queued = n.queued;
  tally_.running = n.running;
}

void JobQueue::release_locked(Worker& worker, bool changed, bool requeued) {
  if (!worker.leased) return;
  worker.leased = false;
  std::lock_guard<std::mutex> lock(tally_mutex_);
  --tally_.busy;
  if (!changed) return;  // a cancel or delete took the task, and recounted
  --tally_.running;
  if (requeued) ++tally_.queued;
}

void JobQueue::release(Worker& worker, bool changed, bool requeued) {
  std::lock_guard<std::mutex> transition(transition_mutex_);
  release_locked(worker, changed, requeued);
}

void JobQueue::kill_running(int64_t experiment_id) {
  for (auto& w : workers_) {
    std::lock_guard<std::mutex> lock(w->mutex);
    if (w->experiment != 0 && (experiment_id == 0 || w->experiment == experiment_id))
      w->process.kill();
  }
}

int64_t JobQueue::submit(const nlohmann::json& body, const std::string& owner) {
  // Counts (in 64 bits: 42,950 sets of 100,000 maps are refused, not wrapped), budgets and
  // every grid of its generated maps are admitted here (422 naming the limit); stored maps are
  // admitted when a worker loads them, under the same limits.
  auto parsed = parse_experiment_spec(body, options_.limits);
  if (!parsed) throw ApiError(ErrorCode::unprocessable, parsed.error().message);
  const ExperimentSpec& spec = *parsed;
  if (auto bad = unsafe_file(spec)) throw ApiError(ErrorCode::unprocessable, *bad);
  if (auto bad = db::check_stored_maps(db_, spec)) throw ApiError(ErrorCode::unprocessable, *bad);
  const auto keys = expand_tasks(spec);
  std::vector<db::TaskRow> tasks(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    tasks[i].map_index = keys[i].map_index;
    tasks[i].problem_index = keys[i].problem_index;
    tasks[i].frontend_index = keys[i].frontend_index;
  }
  db::ExperimentRow row;
  row.name = spec.name;
  row.spec = spec.to_json();
  row.owner = owner;
  row.total_trials = spec.trial_count();
  if (tasks.empty()) row.status = "done";
  int64_t id = 0;
  {
    std::lock_guard<std::mutex> transition(transition_mutex_);
    id = db_.write([&](db::Connection& c) {
      const int64_t new_id = db::insert_experiment(c, row);
      db::insert_tasks(c, new_id, tasks);
      return new_id;
    });
    recount_locked();
  }
  publish_experiment(id);
  wake_.notify_all();
  return id;
}

void JobQueue::cancel(int64_t experiment_id) {
  std::unique_lock<std::mutex> transition(transition_mutex_);
  db_.write([&](db::Connection& c) {
    auto e = db::get_experiment(c, experiment_id);
    if (!e) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(experiment_id));
    if (db::is_final_status(e->status))
      throw ApiError(ErrorCode::conflict,
                     "experiment " + std::to_string(experiment_id) + " is already " + e->status);
    db::cancel_tasks(c, experiment_id);
    db::set_experiment_status(c, experiment_id, "cancelled");
  });
  recount_locked();
  transition.unlock();
  // After the tasks are marked: a worker that leased one earlier either sees it cancelled when
  // it checks, or is listed here and killed (run_one).
  kill_running(experiment_id);
  publish_experiment(experiment_id);
  forget(experiment_id);
}

void JobQueue::remove(int64_t experiment_id) {
  {
    std::lock_guard<std::mutex> transition(transition_mutex_);
    const bool gone =
        db_.write([&](db::Connection& c) { return db::delete_experiment(c, experiment_id); });
    if (!gone)
      throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(experiment_id));
    recount_locked();
  }
  kill_running(experiment_id);
  forget(experiment_id);
}

void JobQueue::worker_loop(Worker& worker, int index) {
  const std::string owner = std::to_string(::getpid()) + ":" + std::to_string(index);
  while (!stop_) {
    bool worked = false;
    try {
      worked = run_one(worker, owner);
      recount(false);
    } catch (const std::exception& e) {
      // A database error outside a task (e.g. the disk is full): back off and retry.
      std::fprintf(stderr, "mpbench serve: job queue: %s\n", e.what());
      worked = false;
    }
    if (!worked) {
      std::unique_lock<std::mutex> lock(wake_mutex_);
      // Also polls: another process may queue work in the same database file.
      wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return stop_.load(); });
    }
  }
}

double JobQueue::cpu_limit_s(const ExperimentSpec& spec) const {
  if (options_.tasks.stage_cpu_s <= 0) return 0;
  const double budget_s = spec.budget.iterations ? 0.0 : spec.budget.time_ms / 1000.0;
  return budget_s + options_.tasks.stage_cpu_s * static_cast<double>(1 + spec.backends.size());
}

bool JobQueue::run_one(Worker& worker, const std::string& owner) {
  bool became_running = false;
  std::optional<db::TaskRow> task;
  {
    std::lock_guard<std::mutex> transition(transition_mutex_);
    task = db_.write([&](db::Connection& c) {
      auto t = db::lease_task(c, owner, options_.lease_seconds);
      if (t) {
        auto e = db::get_experiment(c, t->experiment_id);
        if (e && e->status == "queued") {
          db::set_experiment_status(c, t->experiment_id, "running");
          became_running = true;
        }
      }
      return t;
    });
    if (task) {
      worker.leased = true;
      std::lock_guard<std::mutex> lock(tally_mutex_);
      --tally_.queued;
      ++tally_.running;
      ++tally_.busy;
    }
  }
  if (!task) return false;
  // Whatever way this returns, the worker holds no lease after it (a task the database no longer
  // shows as ours was taken by a cancel or delete, which recounted).
  struct Released {
    JobQueue& queue;
    Worker& w;
    ~Released() { queue.release(w, false, false); }
  } released{*this, worker};
  const Lease lease{*task, owner, &worker};
  const int64_t exp = task->experiment_id;
  if (became_running) publish_experiment(exp);
  auto job = job_for(exp);
  if (!job) return true;  // deleted meanwhile (its tasks went with it)

  {
    std::lock_guard<std::mutex> lock(worker.mutex);
    worker.experiment = exp;
    worker.process.arm();
  }
  struct Idle {
    Worker& w;
    ~Idle() {
      std::lock_guard<std::mutex> lock(w.mutex);
      w.experiment = 0;
    }
  } idle{worker};
  // Cancelled, deleted or stopping since the lease: cancel() and stop() flag first, then look
  // for workers, so checking after arm() leaves no gap.
  const auto now = db_.read([&](db::Connection& c) { return db::get_task(c, task->id); });
  if (stop_ || !now || now->state != "running" || now->lease_owner != owner) {
    if (stop_) requeue(lease, "", false);
    return true;
  }

  const double cpu_s = cpu_limit_s(*job->spec);
  nlohmann::json request = {{"experiment", exp},
                            {"map_index", task->map_index},
                            {"problem_index", task->problem_index},
                            {"frontend_index", task->frontend_index},
                            {"cpu_limit_s", cpu_s}};
  if (!worker.process.knows(exp)) request["spec"] = job->spec_json;
  if (auto why = given_up_map(exp, task->map_index)) request["map_error"] = *why;
  // The wall-clock limit only catches a worker that waits without computing (it never should):
  // at nice 10 on a loaded machine a task may get a few percent of a core, hence the margin.
  const std::chrono::duration<double> wall(
      cpu_s > 0 ? options_.tasks.wall_per_cpu * cpu_s + kWallMarginS : 86400.0);

  const TaskOutcome out = worker.process.run(request, wall);
  switch (out.kind) {
    case TaskOutcome::Kind::answered:
      worker.process.learned(exp);
      if (out.response.value("ok", false)) {
        commit(lease, out.response);
      } else {
        // The engine threw: deterministic, so not retried.
        settle_failure(lease, false, out.response.value("error", std::string("engine error")),
                       true);
      }
      return true;
    case TaskOutcome::Kind::killed:
      // Cancelled or deleted (the row says so already), or the server is stopping.
      if (stop_) requeue(lease, "", false);
      return true;
    case TaskOutcome::Kind::no_worker:
      std::fprintf(stderr, "mpbench serve: job queue: %s\n", out.reason.c_str());
      requeue(lease, out.reason, false);
      return false;  // back off
    case TaskOutcome::Kind::died:
    case TaskOutcome::Kind::timed_out:
      if (out.over_cpu_limit) {
        // CPU time does not depend on the machine's load: another attempt would use it up too.
        char limit[32];
        std::snprintf(limit, sizeof limit, "%.3g", cpu_s);
        settle_failure(lease, out.preparing_map,
                       std::string("it used up its CPU time limit of ") + limit +
                           " s (the front-end budget plus --task-stage-cpu-s per stage)",
                       true);
      } else {
        settle_failure(lease, out.preparing_map, out.reason, false);
      }
      return true;
  }
  return true;
}

void JobQueue::requeue(const Lease& lease, const std::string& why, bool count_attempt) {
  std::lock_guard<std::mutex> transition(transition_mutex_);
  const bool requeued = db_.write([&](db::Connection& c) {
    return db::requeue_task(c, lease.task.id, lease.owner, why, count_attempt);
  });
  release_locked(*lease.worker, requeued, true);
}

void JobQueue::settle_failure(const Lease& lease, bool preparing_map, const std::string& why,
                              bool final) {
  const db::TaskRow& t = lease.task;
  const int64_t exp = t.experiment_id;
  if (preparing_map) {
    // The map, not the task, killed the worker: once it has done so max_attempts times its
    // trials fail at stage "map" with the reason (like a map that could not be made).
    {
      std::lock_guard<std::mutex> lock(cache_mutex_);
      auto& [count, reason] = map_deaths_[{exp, t.map_index}];
      ++count;
      reason = why;
    }
    requeue(lease, why, false);
    return;
  }
  const bool last = final || t.attempts >= options_.tasks.attempts;
  if (!last) {
    requeue(lease, why, true);
    return;
  }
  bool finished = false;
  {
    std::lock_guard<std::mutex> transition(transition_mutex_);
    bool failed = false;
    db_.write([&](db::Connection& c) {
      const std::string reason = final ? why
                                       : why + " (attempt " + std::to_string(t.attempts) + " of " +
                                             std::to_string(options_.tasks.attempts) + ")";
      failed = db::fail_task(c, t.id, lease.owner, reason);
      if (failed) finished = finish_if_complete(c, exp);
    });
    release_locked(*lease.worker, failed, false);
  }
  publish_progress(exp, finished);
  if (finished) {
    publish_experiment(exp);
    forget(exp);
  }
}

void JobQueue::commit(const Lease& lease, const nlohmann::json& response) {
  const db::TaskRow& t = lease.task;
  const int64_t exp = t.experiment_id;
  std::optional<StoredMapReport> report;
  if (const auto it = response.find("map"); it != response.end() && it->is_object())
    report = parse_map_report(*it);
  const std::string uid = response.value("map_uid", std::string());
  // Each trial's result line back into its typed record (the same table wrote it).
  std::vector<std::pair<TrialRecord, const nlohmann::json*>> trials;
  for (const auto& r : response.at("results")) {
    auto record = trial_record_from_json(r.at("line"));
    if (!record) {
      settle_failure(lease, false, "a result line did not read back: " + record.error().message,
                     true);
      return;
    }
    trials.emplace_back(std::move(*record), &r.at("artifacts"));
  }
  bool finished = false;
  std::unique_lock<std::mutex> transition(transition_mutex_);
  bool completed = false;
  db_.write([&](db::Connection& c) {
    if (!db::complete_task(c, t.id, lease.owner)) return;  // cancelled or deleted: drop it
    completed = true;
    std::optional<int64_t> map_row;
    if (report) {
      map_row = db::find_map_id(c, report->row.uid);
      if (!map_row) map_row = db::upsert_map(c, report->row);
      for (auto& p : report->problems) {
        p.map_id = *map_row;
        db::put_problem(c, exp, p);
      }
    } else if (!uid.empty()) {
      map_row = db::find_map_id(c, uid);
    }
    for (const auto& [record, artifacts] : trials) {
      auto id = db::insert_trial(c, exp, t.id, map_row, record);
      if (id) db::put_trajectory(c, *id, *artifacts);
    }
    finished = finish_if_complete(c, exp);
  });
  release_locked(*lease.worker, completed, false);
  transition.unlock();
  publish_progress(exp, finished);
  if (finished) {
    publish_experiment(exp);
    forget(exp);
  }
}

bool JobQueue::finish_if_complete(db::Connection& c, int64_t experiment_id) {
  const auto n = db::count_tasks(c, experiment_id);
  if (n.queued != 0 || n.running != 0) return false;
  auto e = db::get_experiment(c, experiment_id);
  if (!e || db::is_final_status(e->status)) return false;
  if (n.failed == 0) {
    db::set_experiment_status(c, experiment_id, "done");
    return true;
  }
  // The other tasks' trials are stored; the experiment says it is incomplete and why.
  const auto first = db::first_failed_task(c, experiment_id);
  auto parsed = parse_experiment_spec(e->spec, options_.limits);
  std::string message =
      std::to_string(n.failed) + " of " + std::to_string(n.total()) + " tasks failed";
  if (first)
    message += "; first, " + task_name(*first, parsed ? &*parsed : nullptr) + ": " + first->error;
  db::set_experiment_status(c, experiment_id, "failed", message);
  return true;
}

std::shared_ptr<const JobQueue::Job> JobQueue::job_for(int64_t experiment_id) {
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (auto it = jobs_.find(experiment_id); it != jobs_.end()) return it->second;
  }
  auto row = db_.read([&](db::Connection& c) { return db::get_experiment(c, experiment_id); });
  if (!row) return nullptr;
  auto parsed = parse_experiment_spec(row->spec, options_.limits);
  if (!parsed) throw std::runtime_error("stored spec no longer parses: " + parsed.error().message);
  auto job = std::make_shared<Job>();
  job->spec_json = row->spec;
  job->spec = std::make_shared<const ExperimentSpec>(std::move(*parsed));
  std::lock_guard<std::mutex> lock(cache_mutex_);
  jobs_[experiment_id] = job;
  return job;
}

std::optional<std::string> JobQueue::given_up_map(int64_t experiment_id, int map_index) {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  auto it = map_deaths_.find({experiment_id, map_index});
  if (it == map_deaths_.end() || it->second.first < options_.tasks.attempts) return std::nullopt;
  return "preparing this map ended its task worker " + std::to_string(it->second.first) +
         " times; last: " + it->second.second;
}

void JobQueue::publish_progress(int64_t experiment_id, bool force) {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto& last = last_progress_[experiment_id];
    // At most ~4 progress events per second per experiment (docs/api.md).
    if (!force && now - last < std::chrono::milliseconds(250)) return;
    last = now;
  }
  auto e = db_.read([&](db::Connection& c) { return db::get_experiment(c, experiment_id); });
  if (!e) return;
  events_.publish({"progress", nlohmann::json{{"id", e->id},
                                              {"status", e->status},
                                              {"done", e->done_trials},
                                              {"total", e->total_trials}}
                                   .dump()});
}

void JobQueue::publish_experiment(int64_t experiment_id) {
  auto e = db_.read([&](db::Connection& c) { return db::get_experiment(c, experiment_id); });
  if (!e) return;
  events_.publish({"experiment", db::experiment_to_json(*e).dump(
                                     -1, ' ', false, nlohmann::json::error_handler_t::replace)});
}

void JobQueue::forget(int64_t experiment_id) {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  jobs_.erase(experiment_id);
  last_progress_.erase(experiment_id);
  for (auto it = map_deaths_.begin(); it != map_deaths_.end();)
    it = it->first.first == experiment_id ? map_deaths_.erase(it) : std::next(it);
}

}  // namespace mpb::server

#include "mpbench/server/job_queue.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/db/stored_maps.hpp"
#include "mpbench/db/tasks.hpp"
#include "mpbench/db/trials.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/trial.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/server/api_error.hpp"

namespace mpb::server {

struct JobQueue::MapSlot {
  std::mutex mutex;  // held while the map is prepared, so it is prepared once
  std::shared_ptr<const MapInstance> map;
  std::optional<int64_t> row_id;  // the maps row, when the map could be made
  uint64_t used = 0;
};

namespace {

// Maps kept in memory. Tasks are leased in task order, which is map-major, so the workers share
// a few maps at a time; the bound keeps a paper-scale sweep (1,200 maps) out of memory.
size_t map_cache_limit(int workers) {
  return static_cast<size_t>(2 * workers + 2);
}

// A spec naming stored map files may only use relative paths without "..": the server reads
// them from its working directory, and a remote user must not make it read files elsewhere.
std::optional<std::string> unsafe_file(const ExperimentSpec& spec) {
  for (size_t i = 0; i < spec.maps.size(); ++i)
    for (const auto& f : spec.maps[i].files) {
      std::filesystem::path p(f);
      bool up = false;
      for (const auto& part : p)
        if (part == "..") up = true;
      if (p.is_absolute() || up)
        return "maps[" + std::to_string(i) + "].files: '" + f +
               "' must be a relative path without '..'";
    }
  return std::nullopt;
}

}  // namespace

JobQueue::JobQueue(db::Database& db, EventHub& events, QueueOptions options)
    : db_(db), events_(events), options_(options) {
  if (options_.workers <= 0)
    options_.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

JobQueue::~JobQueue() {
  stop();
}

void JobQueue::start() {
  const int requeued = db_.write([](db::Connection& c) { return db::requeue_running(c); });
  (void)requeued;
  stop_ = false;
  for (int i = 0; i < options_.workers; ++i) threads_.emplace_back([this, i] { worker_loop(i); });
}

void JobQueue::stop() {
  stop_ = true;
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

int64_t JobQueue::submit(const nlohmann::json& body, const std::string& owner) {
  auto parsed = parse_experiment_spec(body);
  if (!parsed) throw ApiError(ErrorCode::unprocessable, parsed.error().message);
  const ExperimentSpec& spec = *parsed;
  if (auto bad = unsafe_file(spec)) throw ApiError(ErrorCode::unprocessable, *bad);
  if (auto bad = db::check_stored_maps(db_, spec)) throw ApiError(ErrorCode::unprocessable, *bad);
  const long long trials = spec.trial_count();
  if (trials > options_.max_trials)
    throw ApiError(ErrorCode::unprocessable, "the experiment has " + std::to_string(trials) +
                                                 " trials; this server accepts at most " +
                                                 std::to_string(options_.max_trials) +
                                                 " per experiment");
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
  row.total_trials = trials;
  if (tasks.empty()) row.status = "done";
  const int64_t id = db_.write([&](db::Connection& c) {
    const int64_t new_id = db::insert_experiment(c, row);
    db::insert_tasks(c, new_id, tasks);
    return new_id;
  });
  publish_experiment(id);
  wake_.notify_all();
  return id;
}

void JobQueue::cancel(int64_t experiment_id) {
  db_.write([&](db::Connection& c) {
    auto e = db::get_experiment(c, experiment_id);
    if (!e) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(experiment_id));
    if (db::is_final_status(e->status))
      throw ApiError(ErrorCode::conflict,
                     "experiment " + std::to_string(experiment_id) + " is already " + e->status);
    db::cancel_tasks(c, experiment_id);
    db::set_experiment_status(c, experiment_id, "cancelled");
  });
  publish_experiment(experiment_id);
  forget(experiment_id);
}

void JobQueue::remove(int64_t experiment_id) {
  const bool gone =
      db_.write([&](db::Connection& c) { return db::delete_experiment(c, experiment_id); });
  if (!gone) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(experiment_id));
  forget(experiment_id);
}

void JobQueue::worker_loop(int index) {
  const std::string owner = std::to_string(::getpid()) + ":" + std::to_string(index);
  while (!stop_) {
    bool worked = false;
    try {
      worked = run_one(owner);
    } catch (const std::exception&) {
      // A database error outside a task (e.g. the disk is full): back off and retry.
      worked = false;
    }
    if (!worked) {
      std::unique_lock<std::mutex> lock(wake_mutex_);
      // Also polls: another process may queue work in the same database file.
      wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return stop_.load(); });
    }
  }
}

bool JobQueue::run_one(const std::string& owner) {
  bool became_running = false;
  auto task = db_.write([&](db::Connection& c) {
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
  if (!task) return false;
  const int64_t exp = task->experiment_id;
  if (became_running) publish_experiment(exp);
  bool finished = false;
  try {
    auto spec = spec_for(exp);
    if (!spec) return true;  // deleted meanwhile
    auto slot = map_for(exp, *spec, task->map_index);
    const std::optional<int64_t> map_row = slot->row_id;
    const TaskKey key{task->map_index, task->problem_index, task->frontend_index};
    auto results = run_trial(*spec, *slot->map, key);
    db_.write([&](db::Connection& c) {
      if (!db::complete_task(c, task->id, owner)) return;  // cancelled or deleted: drop it
      for (const auto& r : results) {
        auto id = db::insert_trial(c, exp, task->id, map_row, r.record);
        if (id) db::put_trajectory(c, *id, artifacts_to_json(r.artifacts));
      }
      const auto n = db::count_tasks(c, exp);
      if (n.queued == 0 && n.running == 0) {
        auto e = db::get_experiment(c, exp);
        if (e && !db::is_final_status(e->status)) {
          db::set_experiment_status(c, exp, "done");
          finished = true;
        }
      }
    });
  } catch (const std::exception& ex) {
    // An engine or database failure inside a task is a bug, not a planning failure (those are
    // statuses in the lines): fail the experiment loudly rather than retry forever.
    db_.write([&](db::Connection& c) {
      db::cancel_tasks(c, exp);
      auto e = db::get_experiment(c, exp);
      if (e && !db::is_final_status(e->status))
        db::set_experiment_status(c, exp, "failed", std::string(ex.what()));
    });
    publish_experiment(exp);
    forget(exp);
    return true;
  }
  publish_progress(exp, finished);
  if (finished) {
    publish_experiment(exp);
    forget(exp);
  }
  return true;
}

std::shared_ptr<const ExperimentSpec> JobQueue::spec_for(int64_t experiment_id) {
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (auto it = specs_.find(experiment_id); it != specs_.end()) return it->second;
  }
  auto row = db_.read([&](db::Connection& c) { return db::get_experiment(c, experiment_id); });
  if (!row) return nullptr;
  auto parsed = parse_experiment_spec(row->spec);
  if (!parsed) throw std::runtime_error("stored spec no longer parses: " + parsed.error().message);
  auto spec = std::make_shared<const ExperimentSpec>(std::move(*parsed));
  std::lock_guard<std::mutex> lock(cache_mutex_);
  specs_[experiment_id] = spec;
  return spec;
}

std::shared_ptr<JobQueue::MapSlot> JobQueue::map_for(int64_t experiment_id,
                                                     const ExperimentSpec& spec, int map_index) {
  std::shared_ptr<MapSlot> slot;
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto& s = maps_[{experiment_id, map_index}];
    if (!s) s = std::make_shared<MapSlot>();
    s->used = ++map_clock_;
    slot = s;
    while (maps_.size() > map_cache_limit(options_.workers)) {
      auto oldest = std::min_element(maps_.begin(), maps_.end(), [](const auto& a, const auto& b) {
        return a.second->used < b.second->used;
      });
      maps_.erase(oldest);  // a worker still using it holds its own shared_ptr
    }
  }
  std::lock_guard<std::mutex> lock(slot->mutex);
  if (!slot->map) {
    auto made = prepare_map(spec, map_index, db::stored_map_loader(db_));
    auto map = made ? std::make_shared<const MapInstance>(std::move(*made))
                    : std::make_shared<const MapInstance>(
                          unavailable_map(spec, map_index, made.error().message));
    if (map->error.empty()) {
      store_map(experiment_id, *map);
      slot->row_id = db_.read([&](db::Connection& c) { return db::find_map_id(c, map->id); });
    }
    slot->map = std::move(map);
  }
  return slot;
}

void JobQueue::store_map(int64_t experiment_id, const MapInstance& map) {
  const bool stored =
      db_.read([&](db::Connection& c) { return db::find_map_id(c, map.id).has_value(); });
  db::MapRow row;
  if (!stored) {
    row.uid = map.id;
    row.kind = map.record.kind;
    row.params = map.record.params;
    row.seed = static_cast<int64_t>(map.record.seed);
    const auto& g = map.planning;
    for (int k = 0; k < 3; ++k) {
      row.origin[k] = g.origin()[k];
      row.size[k] = g.size()[k];
      row.dims[k] = g.dims()[k];
    }
    row.resolution = g.resolution();
    row.encoding = "mpmap";
    row.data = encode_mpmap(g);  // encoded outside the write lock
    row.ecs = db::EcsRow{map.ecs.density,
                         map.ecs.clutter,
                         map.ecs.structure,
                         map.ecs.radius,
                         static_cast<int64_t>(map.ecs.cells),
                         static_cast<int64_t>(map.ecs.occupied)};
  }
  db_.write([&](db::Connection& c) {
    int64_t id = 0;
    if (stored) {
      id = db::find_map_id(c, map.id).value_or(0);
    } else {
      id = db::upsert_map(c, row);
    }
    for (size_t p = 0; p < map.problems.size(); ++p) {
      db::ProblemRow pr;
      pr.map_id = id;
      pr.map_index = map.index;
      pr.problem_index = static_cast<int>(p);
      for (int k = 0; k < 3; ++k) {
        pr.start[k] = map.problems[p].start[k];
        pr.goal[k] = map.problems[p].goal[k];
      }
      db::put_problem(c, experiment_id, pr);
    }
  });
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
  specs_.erase(experiment_id);
  last_progress_.erase(experiment_id);
  for (auto it = maps_.begin(); it != maps_.end();)
    it = it->first.first == experiment_id ? maps_.erase(it) : std::next(it);
}

}  // namespace mpb::server

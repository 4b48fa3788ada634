#pragma once
// The persistent job queue: experiments are stored with their tasks in the database; worker
// threads lease tasks, run them through the engine (prepare_map, run_trial) and commit each
// task's trials, artifacts and done state in one transaction. See docs/server.md, "Queue".
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/database.hpp"
#include "mpbench/server/event_hub.hpp"

namespace mpb {
struct ExperimentSpec;
struct MapInstance;
}  // namespace mpb

namespace mpb::server {

struct QueueOptions {
  int workers = 1;
  int lease_seconds = 3600;
  long long max_trials = 1000000;
};

class JobQueue {
 public:
  JobQueue(db::Database& db, EventHub& events, QueueOptions options);
  ~JobQueue();

  // Re-queues tasks a crash left running, then starts the workers.
  void start();
  // Stops after the tasks in flight (their results are committed).
  void stop();

  // Parses and stores a spec, expands its tasks (one transaction); returns the experiment id.
  // Throws ApiError(unprocessable) with the parser's message for a bad spec.
  int64_t submit(const nlohmann::json& spec, const std::string& owner);
  // Cancels the remaining tasks; throws ApiError(not_found / conflict).
  void cancel(int64_t experiment_id);
  void remove(int64_t experiment_id);

  int workers() const { return options_.workers; }

 private:
  struct MapSlot;
  void worker_loop(int index);
  bool run_one(const std::string& owner);
  std::shared_ptr<const ExperimentSpec> spec_for(int64_t experiment_id);
  // The map's slot, prepared (and stored in the database) on first use.
  std::shared_ptr<MapSlot> map_for(int64_t experiment_id, const ExperimentSpec& spec,
                                   int map_index);
  void store_map(int64_t experiment_id, const MapInstance& map);
  void publish_progress(int64_t experiment_id, bool force);
  void publish_experiment(int64_t experiment_id);
  void forget(int64_t experiment_id);

  db::Database& db_;
  EventHub& events_;
  QueueOptions options_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;

  std::mutex cache_mutex_;
  std::map<int64_t, std::shared_ptr<const ExperimentSpec>> specs_;
  std::map<std::pair<int64_t, int>, std::shared_ptr<MapSlot>> maps_;
  uint64_t map_clock_ = 0;  // LRU stamp for maps_
  std::map<int64_t, std::chrono::steady_clock::time_point> last_progress_;
};

}  // namespace mpb::server

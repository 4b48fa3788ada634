#include "mpbench/experiment/runner.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "mpbench/core/stopwatch.hpp"

namespace mpb {
namespace {

// Maps are built on first use by whichever worker needs one first, shared by the workers that
// need it at the same time, and dropped when the shard's last task on that map has finished.
class MapCache {
 public:
  MapCache(const ExperimentSpec& spec, const std::vector<TaskKey>& tasks,
           const StoredMapLoader& load_stored)
      : spec_(spec), load_stored_(load_stored) {
    for (const auto& t : tasks) entries_[t.map_index].remaining++;
  }

  std::shared_ptr<const MapInstance> acquire(int map_index) {
    Entry* entry;
    {
      std::lock_guard lock(mutex_);
      entry = &entries_.at(map_index);
    }
    std::call_once(entry->built, [&] {
      auto made = prepare_map(spec_, map_index, load_stored_, &scans_);
      auto instance = made ? std::make_shared<const MapInstance>(std::move(*made))
                           : std::make_shared<const MapInstance>(
                                 unavailable_map(spec_, map_index, made.error().message));
      std::lock_guard lock(mutex_);
      entry->instance = std::move(instance);
    });
    std::lock_guard lock(mutex_);
    return entry->instance;
  }

  void release(int map_index) {
    std::lock_guard lock(mutex_);
    Entry& entry = entries_.at(map_index);
    if (--entry.remaining == 0) entry.instance.reset();
  }

 private:
  struct Entry {
    std::once_flag built;
    std::shared_ptr<const MapInstance> instance;
    size_t remaining = 0;
  };
  const ExperimentSpec& spec_;
  const StoredMapLoader& load_stored_;
  ScanCache scans_;  // the scans of "real" sets, read once per run
  std::mutex mutex_;
  std::map<int, Entry> entries_;  // std::map: entries never move once made
};

}  // namespace

std::vector<TaskKey> shard_tasks(const ExperimentSpec& spec, const Shard& shard) {
  std::vector<TaskKey> all = expand_tasks(spec), out;
  for (size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(shard.count)) == shard.index - 1)
      out.push_back(all[i]);
  return out;
}

size_t run_experiment(const ExperimentSpec& spec, const RunOptions& options,
                      const std::function<void(const TrialResult&)>& sink) {
  const std::vector<TaskKey> tasks = shard_tasks(spec, options.shard);
  int threads = options.threads > 0 ? options.threads : spec.threads;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(tasks.size())));

  MapCache maps(spec, tasks, options.load_stored);
  std::mutex mutex;    // guards next, finished, delivered and the sink
  size_t next = 0;     // next task to hand out
  size_t flushed = 0;  // tasks [0, flushed) have been delivered
  size_t delivered = 0;
  std::vector<std::optional<std::vector<TrialResult>>> finished(tasks.size());
  const Stopwatch clock;
  RunProgress progress;
  progress.total_trials = tasks.size() * spec.backends.size();

  auto deliver_ready = [&]() {  // with the mutex held: in order, up to the first gap
    while (flushed < tasks.size() && finished[flushed]) {
      for (const auto& r : *finished[flushed]) sink(r);
      delivered += finished[flushed]->size();
      finished[flushed].reset();
      ++flushed;
    }
  };

  auto worker = [&]() {
    for (;;) {
      size_t i;
      {
        std::lock_guard lock(mutex);
        if (next >= tasks.size() || (options.stop && options.stop->load())) return;
        i = next++;
      }
      const TaskKey& key = tasks[i];
      std::vector<TrialResult> results;
      {
        auto map = maps.acquire(key.map_index);
        results = run_trial(spec, *map, key);
      }
      maps.release(key.map_index);
      std::lock_guard lock(mutex);
      progress.done_trials += results.size();
      finished[i] = std::move(results);
      deliver_ready();
      if (options.on_progress) {
        progress.elapsed_s = clock.elapsed_ms() / 1000.0;
        options.on_progress(progress);
      }
    }
  };

  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  // Stopped early: deliver what finished after a gap too, still in task order.
  for (size_t i = flushed; i < tasks.size(); ++i)
    if (finished[i]) {
      for (const auto& r : *finished[i]) sink(r);
      delivered += finished[i]->size();
    }
  return delivered;
}

}  // namespace mpb

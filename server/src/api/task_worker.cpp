#include "mpbench/server/task_worker.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <list>
#include <map>
#include <memory>

#include "mpbench/db/database.hpp"
#include "mpbench/db/stored_maps.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/trial.hpp"
#include "task_protocol.hpp"

namespace mpb::server {

namespace {

using nlohmann::json;

double cpu_seconds_used() {
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The kernel sends SIGXCPU (which ends this process) once this task has used `seconds` of CPU.
void limit_cpu(double seconds) {
  rlimit r{};
  ::getrlimit(RLIMIT_CPU, &r);
  r.rlim_cur =
      seconds > 0 ? static_cast<rlim_t>(std::ceil(cpu_seconds_used() + seconds)) : RLIM_INFINITY;
  if (r.rlim_max != RLIM_INFINITY && r.rlim_cur > r.rlim_max) r.rlim_cur = r.rlim_max;
  ::setrlimit(RLIMIT_CPU, &r);
}

// Maps prepared in this process; tasks come map-major, so a few suffice.
class MapCache {
 public:
  std::shared_ptr<const MapInstance> find(int64_t experiment, int index) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->experiment == experiment && it->index == index) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->map;
      }
    return nullptr;
  }
  void put(int64_t experiment, int index, std::shared_ptr<const MapInstance> map) {
    entries_.push_front({experiment, index, std::move(map)});
    while (entries_.size() > kSize) entries_.pop_back();
  }

 private:
  static constexpr size_t kSize = 4;
  struct Entry {
    int64_t experiment;
    int index;
    std::shared_ptr<const MapInstance> map;
  };
  std::list<Entry> entries_;
};

class Worker {
 public:
  explicit Worker(const TaskWorkerOptions& o) : options_(o) {}

  json handle(const json& request) {
    const int64_t experiment = request.at("experiment").get<int64_t>();
    if (request.contains("spec")) {
      auto parsed = parse_experiment_spec(request["spec"], options_.limits);
      if (!parsed)
        return {{"ok", false},
                {"error", "the stored spec no longer parses: " + parsed.error().message}};
      specs_[experiment] = std::make_shared<const ExperimentSpec>(std::move(*parsed));
      while (specs_.size() > 16) specs_.erase(specs_.begin());
    }
    auto spec_it = specs_.find(experiment);
    if (spec_it == specs_.end())
      return {{"ok", false},
              {"error",
               "the worker was not sent experiment " + std::to_string(experiment) + "'s spec"}};
    const ExperimentSpec& spec = *spec_it->second;
    const TaskKey key{request.at("map_index").get<int>(), request.at("problem_index").get<int>(),
                      request.at("frontend_index").get<int>()};
    limit_cpu(request.value("cpu_limit_s", 0.0));

    json report = nullptr;
    auto map = maps_.find(experiment, key.map_index);
    if (!map) {
      if (request.contains("map_error")) {
        map = std::make_shared<const MapInstance>(
            unavailable_map(spec, key.map_index, request["map_error"].get<std::string>()));
      } else {
        write_frame(options_.out_fd, {{"phase", "map"}});
        auto made = prepare_map(spec, key.map_index, loader(), &scans_);
        map = made ? std::make_shared<const MapInstance>(std::move(*made))
                   : std::make_shared<const MapInstance>(
                         unavailable_map(spec, key.map_index, made.error().message));
        if (map->error.empty()) report = map_report(*map);
      }
      maps_.put(experiment, key.map_index, map);
    }
    // From here a death is the task's, not its map's (and the queue shows the worker planning).
    write_frame(options_.out_fd, {{"phase", "task"}});
    json results = json::array();
    for (const auto& r : run_trial(spec, *map, key))
      results.push_back(
          {{"line", to_json(r.record)}, {"artifacts", artifacts_to_json(r.artifacts)}});
    return {{"ok", true},
            {"map_uid", map->error.empty() ? map->id : std::string()},
            {"map", std::move(report)},
            {"results", std::move(results)}};
  }

 private:
  StoredMapLoader loader() {
    return [this](int64_t id) -> Result<StoredMap> {
      if (!db_) db_ = std::make_unique<db::Database>(options_.db_path);
      return db::stored_map_loader(*db_)(id);
    };
  }

  const TaskWorkerOptions& options_;
  std::map<int64_t, std::shared_ptr<const ExperimentSpec>> specs_;
  MapCache maps_;
  ScanCache scans_;  // scans of "real" map sets, read once and shared by the crops cut from them
  std::unique_ptr<db::Database> db_;
};

}  // namespace

// ASan and TSan reserve terabytes of address space for their shadow memory at start-up and
// later, so an address-space cap starves them ("Failed to mmap") long before the task uses its
// share: sanitizer builds (scripts/sanitize.sh) run the workers without --task-memory-mb's cap.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kAddressSpaceCapWorks = false;
#else
constexpr bool kAddressSpaceCapWorks = true;
#endif

int run_task_worker(const TaskWorkerOptions& options) {
  // Dies with the server (even a kill -9 of it), never outlives it as an orphan.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() == 1) return 1;
  if (options.nice > 0) ::setpriority(PRIO_PROCESS, 0, options.nice);
  const rlimit no_core{0, 0};  // a crash or SIGXCPU leaves no core file in the server's folder
  ::setrlimit(RLIMIT_CORE, &no_core);
  if (kAddressSpaceCapWorks && options.memory_mb > 0) {
    const rlim_t bytes = static_cast<rlim_t>(options.memory_mb) << 20;
    rlimit r{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &r);
  }
  Worker worker(options);
  for (;;) {
    json request;
    const auto status =
        read_frame(options.in_fd, std::chrono::steady_clock::time_point::max(), request);
    if (status == FrameStatus::closed) return 0;
    if (status != FrameStatus::ok) return 2;
    json response;
    try {
      response = worker.handle(request);
    } catch (const std::bad_alloc&) {
      response = {{"ok", false},
                  {"error", options.memory_mb
                                ? "out of memory (the task worker's limit is " +
                                      std::to_string(options.memory_mb) + " MB, --task-memory-mb)"
                                : std::string("out of memory")}};
    } catch (const std::exception& e) {
      response = {{"ok", false}, {"error", e.what()}};
    }
    if (!write_frame(options.out_fd, response)) return 0;
  }
}

}  // namespace mpb::server

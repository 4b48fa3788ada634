#pragma once
// Computes, in the background, what the experiment page asks first (the summary, the plots'
// default aggregates: distributions of total_ms, success against ECS, the first two pairs
// compared; and the ECS page's scatter of it) for every finished experiment whose answers are not yet at its current results
// version, and leaves them in the memory and database caches (experiment_cache.hpp). So the first
// visit to an experiment that ended, or was imported, while the server ran finds its million
// trials already reduced; a server started on a lab database does it once per experiment
// version (stored answers are found, not recomputed). Running experiments are left to the page's
// own requests: their version moves with every trial.
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "app.hpp"

namespace mpb::server {

class AnswerWarmer {
 public:
  explicit AnswerWarmer(App& app) : app_(app) {}
  ~AnswerWarmer() { stop(); }
  void start();
  void stop();  // waits for the answer being computed, if any

 private:
  void loop();
  bool warm_one();  // false: nothing was left to warm
  void warm(int64_t id, const nlohmann::json& spec);

  App& app_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::map<int64_t, std::string> warmed_;  // experiment -> the version its answers were made at
};

}  // namespace mpb::server

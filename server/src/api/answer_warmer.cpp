#include "answer_warmer.hpp"

#include <chrono>
#include <iostream>
#include <regex>
#include <utility>
#include <vector>

#include "handlers_plots.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/trials.hpp"

namespace mpb::server {

namespace {

// How often the list of experiments is looked at for one that ended or got imported trials.
constexpr auto kPollEvery = std::chrono::seconds(2);

// Asks the server itself, through the route's handler, so the answer lands under exactly the
// key and parameters (defaults included) the page's own request will use.
void ask(App& app, Handler handler, std::string path,
         const std::vector<std::pair<std::string, std::string>>& params) {
  httplib::Request req;
  req.method = "GET";
  req.path = std::move(path);
  static const std::regex experiment_path(R"(^/api/experiments/(\d+)/)");
  std::regex_search(req.path, req.matches, experiment_path);
  for (const auto& [k, v] : params) req.params.emplace(k, v);
  httplib::Response res;
  try {
    handler(app, req, res);
  } catch (const std::exception& e) {  // a deleted experiment, a spec without two pairs
    std::cerr << "mpbench serve: warming " << req.path << ": " << e.what() << "\n";
  }
}

}  // namespace

void AnswerWarmer::start() {
  thread_ = std::thread([this] { loop(); });
}

void AnswerWarmer::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void AnswerWarmer::loop() {
  for (;;) {
    bool more = false;
    try {
      more = warm_one();
    } catch (const std::exception& e) {  // the database is busy or gone: try again later
      std::cerr << "mpbench serve: warming answers: " << e.what() << "\n";
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_) return;
    if (!more) wake_.wait_for(lock, kPollEvery, [this] { return stopping_; });
    if (stopping_) return;
  }
}

bool AnswerWarmer::warm_one() {
  struct Candidate {
    int64_t id;
    std::string version;
    nlohmann::json spec;
  };
  std::vector<Candidate> todo;
  app_.db.read([&](db::Connection& c) {
    for (const auto& e : db::list_experiments(c)) {  // newest first
      if (!db::is_final_status(e.status) || e.done_trials == 0) continue;
      std::string version = db::experiment_results_version(c, e.id);
      if (auto it = warmed_.find(e.id); it != warmed_.end() && it->second == version) continue;
      todo.push_back({e.id, std::move(version), e.spec});
      break;
    }
  });
  if (todo.empty()) return false;
  warm(todo[0].id, todo[0].spec);
  warmed_[todo[0].id] = todo[0].version;
  ++app_.experiments_warmed;
  return true;
}

void AnswerWarmer::warm(int64_t id, const nlohmann::json& spec) {
  const std::string base = "/api/experiments/" + std::to_string(id);
  const std::vector<std::pair<std::string, std::string>> none;
  ask(app_, get_summary, base + "/summary", none);
  ask(app_, get_distributions, base + "/distributions", {{"metric", "total_ms"}});
  ask(app_, get_success_by_ecs, base + "/success-by-ecs", none);
  // The ECS page's scatter of this experiment (pages/ecs.js: its default 2-D grid).
  ask(app_, get_ecs, "/api/ecs", {{"experiment_id", std::to_string(id)}});
  // The page's default pairs (pages/paired-section.js): the first two of front-ends x back-ends,
  // front-end major.
  std::vector<std::string> pairs;
  for (const auto& fe : spec.value("frontends", nlohmann::json::array()))
    for (const auto& be : spec.value("backends", nlohmann::json::array()))
      if (fe.is_string() && be.is_string())
        pairs.push_back(fe.get<std::string>() + "/" + be.get<std::string>());
  if (pairs.size() >= 2 && pairs[0] != pairs[1])
    ask(app_, get_paired_comparison, base + "/paired",
        {{"a", pairs[0]}, {"b", pairs[1]}, {"metric", "total_ms"}});
}

}  // namespace mpb::server

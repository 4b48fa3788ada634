#include "studies_runner.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <utility>

#include "mpbench/core/child_process.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/studies.hpp"
#include "mpbench/experiment/wilson.hpp"
#include "mpbench/server/api_error.hpp"

namespace mpb::server {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The child answers an ask or a tell at once (TPE over a few hundred trials takes well under a
// second); one that is silent this long is stuck and the study fails.
constexpr double kChildReplyMs = 600'000;
constexpr size_t kMaxChildLine = 1u << 20;
constexpr auto kPoll = std::chrono::milliseconds(250);

struct StudyFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string trial_label(const db::StudyRow& s, const db::StudyTrialRow& t) {
  const std::string what = t.role == "search"           ? "trial " + std::to_string(t.number)
                           : t.role == "held_out_tuned" ? "held-out, tuned"
                                                        : "held-out, start";
  return s.name + " (study " + std::to_string(s.id) + ", " + what + ")";
}

json held_out_json(const db::StudyTrialRow& t) {
  const auto w = wilson_interval(t.successes, t.trials);
  return {
      {"params", t.params},
      {"experiment_id", t.experiment_id ? json(*t.experiment_id) : json(nullptr)},
      {"state", t.state},
      {"trials", t.trials},
      {"successes", t.successes},
      {"rate", t.trials ? static_cast<double>(t.successes) / static_cast<double>(t.trials) : 0.0},
      {"wilson95", {w.lower, w.upper}},
      {"cost", t.cost ? json(*t.cost) : json(nullptr)}};
}

}  // namespace

std::string find_tune_script() {
  if (const char* env = std::getenv("MPBENCH_TUNE_SCRIPT")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& candidate :
       {exe.parent_path() / ".." / "scripts" / "tune.py", fs::path("scripts") / "tune.py"})
    if (!ec && fs::is_regular_file(candidate)) return fs::weakly_canonical(candidate).string();
  return "";
}

json study_detail(const db::StudyRow& study, const std::vector<db::StudyTrialRow>& trials) {
  json out = db::study_to_json(study);
  json history = json::array();
  json held = json::object();
  const db::StudyTrialRow* best = nullptr;
  int done = 0;
  for (const auto& t : trials) {
    if (t.role != "search") {
      held[t.role == "held_out_tuned" ? "tuned" : "start"] = held_out_json(t);
      continue;
    }
    json h = db::study_trial_to_json(t);
    if (t.value) {
      ++done;
      if (!best || *t.value > *best->value) best = &t;
    }
    h["best_value"] = best ? json(*best->value) : json(nullptr);
    history.push_back(std::move(h));
  }
  out["history"] = std::move(history);
  out["best"] = best ? db::study_trial_to_json(*best) : json(nullptr);
  out["held_out"] = held.empty() ? json(nullptr) : held;
  out["progress"] = {{"done", done}, {"total", study.n_trials}};
  return out;
}

StudyRunner::StudyRunner(db::Database& db, JobQueue& queue, EventHub& events, StudyOptions options)
    : db_(db), queue_(queue), events_(events), options_(std::move(options)) {}

StudyRunner::~StudyRunner() {
  stop();
}

void StudyRunner::start() {
  db_.write([](db::Connection& c) { return db::requeue_running_studies(c); });
  stop_ = false;
  thread_ = std::thread([this] { loop(); });
}

void StudyRunner::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

int64_t StudyRunner::submit(const json& body, const std::string& owner) {
  const StudyRequest request = parse_study_request(body, options_.limits, options_.study_limits);
  db::StudyRow row;
  row.name = request.name;
  row.request = request.to_json();
  row.owner = owner;
  row.n_trials = request.n_trials;
  const int64_t id = db_.write([&](db::Connection& c) { return db::insert_study(c, row); });
  publish(id);
  wake_.notify_all();
  return id;
}

namespace {

std::vector<int64_t> experiments_of(db::Connection& c, int64_t study_id) {
  std::vector<int64_t> out;
  for (const auto& t : db::list_study_trials(c, study_id))
    if (t.experiment_id) out.push_back(*t.experiment_id);
  return out;
}

}  // namespace

void StudyRunner::cancel(int64_t study_id) {
  const auto experiments = db_.write([&](db::Connection& c) {
    auto s = db::get_study(c, study_id);
    if (!s) throw ApiError(ErrorCode::not_found, "no study " + std::to_string(study_id));
    if (db::is_final_status(s->status))
      throw ApiError(ErrorCode::conflict,
                     "study " + std::to_string(study_id) + " is already " + s->status);
    db::set_study_status(c, study_id, "cancelled");
    return experiments_of(c, study_id);
  });
  // The runner stops at its next look at the study; the experiment it waits for stops now.
  for (const int64_t e : experiments) {
    try {
      queue_.cancel(e);
    } catch (const ApiError&) {
      // already final or gone
    }
  }
  wake_.notify_all();
  publish(study_id);
}

void StudyRunner::remove(int64_t study_id) {
  const auto experiments = db_.write([&](db::Connection& c) {
    auto s = db::get_study(c, study_id);
    if (!s) throw ApiError(ErrorCode::not_found, "no study " + std::to_string(study_id));
    if (!db::is_final_status(s->status)) db::set_study_status(c, study_id, "cancelled");
    return experiments_of(c, study_id);
  });
  for (const int64_t e : experiments) {
    try {
      queue_.remove(e);  // kills its running tasks too
    } catch (const ApiError&) {
      // already gone
    }
  }
  db_.write([&](db::Connection& c) { db::delete_study(c, study_id); });
  wake_.notify_all();
}

void StudyRunner::loop() {
  while (!stop_) {
    std::optional<db::StudyRow> study;
    try {
      study = db_.write([](db::Connection& c) { return db::lease_study(c); });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mpbench serve: studies: %s\n", e.what());
    }
    if (!study) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return stop_.load(); });
      continue;
    }
    publish(study->id);
    std::optional<std::string> failure;
    try {
      run(*study);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    if (stop_) break;  // stays running: resumed on the next start
    db_.write([&](db::Connection& c) {
      auto now = db::get_study(c, study->id);
      if (now && now->status == "running")
        db::set_study_status(c, study->id, failure ? "failed" : "done", failure);
    });
    publish(study->id);
  }
}

bool StudyRunner::still_running(int64_t study_id) {
  auto s = db_.read([&](db::Connection& c) { return db::get_study(c, study_id); });
  return s && s->status == "running";
}

void StudyRunner::run(const db::StudyRow& study) {
  StudyRequest request;
  try {
    request = parse_study_request(study.request, options_.limits, options_.study_limits);
  } catch (const ApiError& e) {
    throw StudyFailed(std::string("the stored study no longer parses: ") + e.what());
  }
  auto rows = db_.read([&](db::Connection& c) { return db::list_study_trials(c, study.id); });
  auto find_row = [&](const std::string& role, int number) -> db::StudyTrialRow* {
    for (auto& r : rows)
      if (r.role == role && r.number == number) return &r;
    return nullptr;
  };

  // Finished search trials are told to the new child as history, unfinished ones asked again
  // (their experiments are waited for, not run twice).
  json done = json::array(), pending = json::array();
  for (const auto& r : rows) {
    if (r.role != "search") continue;
    if (r.value)
      done.push_back({{"number", r.number}, {"params", r.params}, {"value", *r.value}});
    else
      pending.push_back({{"number", r.number}, {"params", r.params}});
  }
  if (options_.child_command.empty() || options_.child_command[0].empty())
    throw StudyFailed("scripts/tune.py was not found beside the executable (MPBENCH_TUNE_SCRIPT)");
  ChildProcess child;
  std::string why;
  if (!child.start({options_.child_command, "", "", /*search_path=*/true, /*nonblocking=*/true},
                   why))
    throw StudyFailed("cannot start the tuning child: " + why);
  auto send = [&](const json& message) {
    if (!child.write_line(message.dump(), kChildReplyMs, why))
      throw StudyFailed("the tuning child stopped reading: " + why);
  };
  auto receive = [&]() {
    std::string line;
    switch (child.read_line(line, kChildReplyMs, kMaxChildLine)) {
      case ChildProcess::Read::line:
        break;
      case ChildProcess::Read::closed:
        throw StudyFailed("the tuning child ended: " + child.ended_how(2000));
      case ChildProcess::Read::timeout:
        throw StudyFailed("the tuning child did not answer within 10 minutes");
      case ChildProcess::Read::too_long:
        throw StudyFailed("the tuning child wrote a line over 1 MiB");
    }
    auto message = json::parse(line, nullptr, false);
    if (!message.is_object())
      throw StudyFailed("the tuning child wrote something that is not a JSON object: " +
                        line.substr(0, 200));
    if (message.contains("error"))
      throw StudyFailed("the tuning child: " + message["error"].dump());
    return message;
  };
  send({{"setup",
         {{"space", request.space_json()},
          {"seed", request.seed},
          {"n_trials", request.n_trials},
          {"start", request.start},
          {"done", done},
          {"pending", pending}}}});

  json best_params;
  for (;;) {
    const json message = receive();
    if (message.contains("best")) {
      best_params = message["best"].at("params");
      break;
    }
    if (!message.contains("ask"))
      throw StudyFailed("the tuning child wrote an unknown message: " + message.dump());
    const int number = message["ask"].at("number").get<int>();
    db::StudyTrialRow* existing = find_row("search", number);
    db::StudyTrialRow row = existing ? *existing : db::StudyTrialRow{};
    if (!existing) {
      row.study_id = study.id;
      row.role = "search";
      row.number = number;
      row.params = message["ask"].at("params");
    }
    if (!judge(study, request, row, false)) return;
    send({{"tell",
           {{"number", number},
            {"trials", row.trials},
            {"successes", row.successes},
            {"cost", row.cost ? json(*row.cost) : json(nullptr)},
            {"cost_ref", request.cost_ref}}}});
    const json told = receive();
    if (!told.contains("told"))
      throw StudyFailed("the tuning child wrote an unknown message: " + told.dump());
    row.value = told["told"].at("value").get<double>();
    row.state = "done";
    db_.write([&](db::Connection& c) {
      db::put_study_trial(c, row);
      db::set_study_importances(c, study.id, told["told"].value("importances", json::object()));
    });
    publish(study.id);
  }
  child.stop();

  if (!request.held_out) return;
  const std::vector<std::pair<std::string, json>> sets = {{"held_out_start", request.start},
                                                          {"held_out_tuned", best_params}};
  for (const auto& [role, params] : sets) {
    db::StudyTrialRow* existing = find_row(role, 0);
    db::StudyTrialRow row = existing ? *existing : db::StudyTrialRow{};
    if (!existing) {
      row.study_id = study.id;
      row.role = role;
      row.params = params;
    }
    if (!judge(study, request, row, true)) return;
    row.state = "done";
    db_.write([&](db::Connection& c) { db::put_study_trial(c, row); });
    publish(study.id);
  }
}

bool StudyRunner::judge(const db::StudyRow& study, const StudyRequest& request,
                        db::StudyTrialRow& row, bool held_out_set) {
  std::optional<db::ExperimentRow> experiment;
  if (row.experiment_id)
    experiment =
        db_.read([&](db::Connection& c) { return db::get_experiment(c, *row.experiment_id); });
  if (!experiment || experiment->status == "cancelled") {
    // Between this check and the insert a cancel may come: the study is looked at again below.
    if (!still_running(study.id)) return false;
    const json spec = request.trial_spec(row.params, held_out_set, trial_label(study, row));
    try {
      row.experiment_id = queue_.submit(spec, study.owner);
    } catch (const ApiError& e) {
      throw StudyFailed(trial_label(study, row) + ": the experiment was refused: " + e.what());
    }
    row.state = "running";
    db_.write([&](db::Connection& c) { db::put_study_trial(c, row); });
    publish(study.id);
    // A cancel that listed the study's experiments before this row was written did not see this
    // one: the runner, which sees the cancel now, stops it itself.
    if (!still_running(study.id)) {
      try {
        queue_.cancel(*row.experiment_id);
      } catch (const ApiError&) {
        // already final
      }
      return false;
    }
  }
  const int64_t id = *row.experiment_id;
  for (;;) {
    if (stop_ || !still_running(study.id)) return false;
    experiment = db_.read([&](db::Connection& c) { return db::get_experiment(c, id); });
    if (!experiment)
      throw StudyFailed("experiment " + std::to_string(id) + " (" + trial_label(study, row) +
                        ") was deleted");
    if (db::is_final_status(experiment->status)) break;
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, kPoll, [&] { return stop_.load(); });
  }
  if (experiment->status == "cancelled")
    throw StudyFailed("experiment " + std::to_string(id) + " (" + trial_label(study, row) +
                      ") was cancelled");
  // A failed experiment (some tasks failed) is scored on the trials it has: those are the ones
  // the planner was judged on; the reason stays with the row.
  if (experiment->status == "failed") row.error = experiment->error;
  const auto score = db_.read([&](db::Connection& c) {
    return db::score_experiment(c, id, request.frontend, request.backend, request.cost);
  });
  row.trials = score.trials;
  row.successes = score.successes;
  row.cost = score.cost;
  return true;
}

void StudyRunner::publish(int64_t study_id) {
  auto s = db_.read([&](db::Connection& c) { return db::get_study(c, study_id); });
  if (!s) return;
  auto trials = db_.read([&](db::Connection& c) { return db::list_study_trials(c, study_id); });
  json detail = study_detail(*s, trials);
  events_.publish({"study", json{{"id", s->id},
                                 {"status", s->status},
                                 {"progress", detail["progress"]},
                                 {"best", detail["best"]}}
                                .dump(-1, ' ', false, json::error_handler_t::replace)});
}

}  // namespace mpb::server

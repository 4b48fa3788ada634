#pragma once
// Tuning studies in the server (docs/tuning.md, "Studies in the server"). One runner thread takes
// the oldest queued study, starts the tuning child (scripts/tune.py --serve: Optuna's TPE,
// ask/tell over JSON lines) and, for each parameter set it asks for, submits an experiment to the
// job queue (so the trials run in task worker processes like any other: bounded, cancellable,
// restart-safe), waits for it, scores it from the database and tells the child. The held-out
// comparison is two more experiments. Every judged set is a study_trials row, so a restarted
// server resumes a study where it stopped.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/studies.hpp"
#include "mpbench/server/event_hub.hpp"
#include "mpbench/server/job_queue.hpp"
#include "studies_request.hpp"

namespace mpb::server {

struct StudyOptions {
  std::vector<std::string> child_command;  // {".../scripts/tune.py", "--serve"}
  AdmissionLimits limits;
  StudyLimits study_limits;
};

// <dir of the executable>/../scripts/tune.py, else ./scripts/tune.py; MPBENCH_TUNE_SCRIPT
// overrides both. "" when none exists.
std::string find_tune_script();

class StudyRunner {
 public:
  StudyRunner(db::Database& db, JobQueue& queue, EventHub& events, StudyOptions options);
  ~StudyRunner();

  void start();  // re-queues studies a crash left running, starts the runner thread
  void stop();   // the running study stays running in the database: resumed on the next start

  // Parses (422 naming the key) and stores a study; returns its id.
  int64_t submit(const nlohmann::json& body, const std::string& owner);
  void cancel(int64_t study_id);  // 404 / 409 when already final
  void remove(int64_t study_id);  // with the experiments that judged it

 private:
  void loop();
  void run(const db::StudyRow& study);
  // Submits (or, after a restart, finds) the experiment judging `values`; waits for it; scores
  // it. False when the study was cancelled or deleted, or the server stops, meanwhile.
  bool judge(const db::StudyRow& study, const StudyRequest& request, db::StudyTrialRow& row,
             bool held_out_set);
  bool still_running(int64_t study_id);
  void publish(int64_t study_id);

  db::Database& db_;
  JobQueue& queue_;
  EventHub& events_;
  StudyOptions options_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
};

// GET /api/studies/{id}'s body: the study, its history (value and best so far per trial), the
// best trial, importances and the held-out comparison with Wilson 95 % intervals.
nlohmann::json study_detail(const db::StudyRow& study,
                            const std::vector<db::StudyTrialRow>& trials);

}  // namespace mpb::server

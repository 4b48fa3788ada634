#pragma once
// Tuning studies (docs/tuning.md): a study's canonical request and status, and its trials, each
// the parameter set Optuna asked for, the experiment that judged it and the objective it scored.
// The held-out comparison is two more rows (roles held_out_start, held_out_tuned).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct StudyRow {
  int64_t id = 0;
  std::string name;
  nlohmann::json request = nlohmann::json::object();  // canonical (studies_request.cpp)
  std::string status = "queued";                      // queued, running, done, failed, cancelled
  std::string owner;
  std::string created;
  std::optional<std::string> started, finished, error;
  int n_trials = 0;
  nlohmann::json importances = nlohmann::json::object();  // parameter -> share of variance
};

// One judged parameter set. role: "search" (number = Optuna's trial number), or
// "held_out_start" / "held_out_tuned" (number 0).
struct StudyTrialRow {
  int64_t study_id = 0;
  std::string role = "search";
  int number = 0;
  nlohmann::json params = nlohmann::json::object();
  std::optional<int64_t> experiment_id;
  std::string state = "running";  // running, done, failed
  std::optional<double> value;    // the objective (search rows)
  int64_t trials = 0, successes = 0;
  std::optional<double> cost;  // mean cost of the objective's kind
  std::optional<std::string> error;
};

int64_t insert_study(Connection& c, StudyRow& s);
std::optional<StudyRow> get_study(Connection& c, int64_t id);
std::vector<StudyRow> list_studies(Connection& c);  // newest first
// Sets the status and its timestamp (started for running, finished for a final one).
void set_study_status(Connection& c, int64_t id, const std::string& status,
                      const std::optional<std::string>& error = std::nullopt);
void set_study_importances(Connection& c, int64_t id, const nlohmann::json& importances);
// The oldest queued study, now running; nullopt when none is queued.
std::optional<StudyRow> lease_study(Connection& c);
// Studies a crash left running go back to queued (their finished trials stay).
int requeue_running_studies(Connection& c);
// Deletes the study, its trials and the experiments that judged them; false when absent.
bool delete_study(Connection& c, int64_t id);

void put_study_trial(Connection& c, const StudyTrialRow& t);  // insert or replace
std::vector<StudyTrialRow> list_study_trials(Connection& c, int64_t study_id);

// Success count and mean cost of one planner's trials in an experiment. backend empty: the
// front-end's (one trial per task, the first back-end's); else that back-end's total success.
// cost "compute_ms": mean front-end (+ corridor + back-end) time over all trials;
// "duration_s": mean trajectory duration over the successful ones.
struct StudyScore {
  int64_t trials = 0, successes = 0;
  std::optional<double> cost;
};
StudyScore score_experiment(Connection& c, int64_t experiment_id, const std::string& frontend,
                            const std::string& backend, const std::string& cost);

nlohmann::json study_to_json(const StudyRow& s);
nlohmann::json study_trial_to_json(const StudyTrialRow& t);

}  // namespace mpb::db

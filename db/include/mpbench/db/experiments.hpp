#pragma once
// Experiments: the stored spec, status, owner, timestamps and the error of a failed one.
// Progress is always counted from the trials table, never cached in the row.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct ExperimentRow {
  int64_t id = 0;
  std::string name;
  nlohmann::json spec = nlohmann::json::object();
  std::string status = "queued";  // queued, running, done, failed, cancelled
  std::string owner;
  std::string created;
  std::optional<std::string> started, finished, error;
  int64_t total_trials = 0;
  int64_t done_trials = 0;  // filled by get/list: its trials (a count kept by a trigger)
};

int64_t insert_experiment(Connection& c, ExperimentRow& e);
std::optional<ExperimentRow> get_experiment(Connection& c, int64_t id);
std::vector<ExperimentRow> list_experiments(Connection& c);  // newest first
bool experiment_exists(Connection& c, int64_t id);           // without counting its trials
// The most recent experiment of that name (imports attach to it).
std::optional<int64_t> find_experiment_id(Connection& c, const std::string& name);
// Sets the status and the matching timestamp (started for running, finished for a final one).
void set_experiment_status(Connection& c, int64_t id, const std::string& status,
                           const std::optional<std::string>& error = std::nullopt);
void set_total_trials(Connection& c, int64_t id, int64_t total);
bool delete_experiment(Connection& c, int64_t id);
int64_t count_trials(Connection& c, int64_t experiment_id);

bool is_final_status(const std::string& status);
nlohmann::json experiment_to_json(const ExperimentRow& e);

// Problems as sampled for one of the experiment's maps.
struct ProblemRow {
  int64_t map_id = 0;
  int map_index = 0;
  int problem_index = 0;
  std::array<double, 3> start{}, goal{};
};
void put_problem(Connection& c, int64_t experiment_id, const ProblemRow& p);
std::vector<ProblemRow> list_problems(Connection& c, int64_t experiment_id);

}  // namespace mpb::db

#pragma once
// A tuning study as POST /api/studies gives it (docs/tuning.md, "Studies in the server"): the
// planner pair it judges (a front-end, optionally a back-end), which of their parameters over
// which ranges (inside their ParamSpecs; one joint search space, a back-end's names prefixed by
// it), the map sets it is judged on and the held-out ones, the objective, the trial budget and
// the seed. Parsing checks all of it before anything is stored or run, and bounds the work a
// study may ask for.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"

namespace mpb::server {

// What one study may ask for (422 beyond).
struct StudyLimits {
  int max_n_trials = 200;              // study trials (parameter sets judged)
  int max_params = 16;                 // tuned parameters
  int64_t max_trials_per_set = 20000;  // planning trials one parameter set is judged on
};

struct TunedParam {
  std::string name;     // in the search space: "range", or prefixed by its planner "gcopter.rho_t"
  std::string planner;  // the study's front-end or back-end it belongs to
  std::string param;    // the planner's own name for it
  bool of_backend = false;
  double low = 0, high = 0;
  bool integer = false, log = false;
  std::vector<std::string> choices;  // non-empty: a choice parameter
};

struct StudyRequest {
  std::string name = "study";
  std::string frontend;
  std::string backend;  // empty: judged on front-end success; else on total success with it
  std::vector<TunedParam> params;
  nlohmann::json start = nlohmann::json::object();  // the first trial's values (every tuned one)
  // The tuned values per planner: {"frontend_params": {fe: {...}}, "backend_params": {be: {...}}}
  // with only the planners that have tuned parameters ("use the best parameters" applies it).
  nlohmann::json planner_params(const nlohmann::json& values) const;
  nlohmann::json spec;                     // the experiment spec the sets are judged on
  std::optional<nlohmann::json> held_out;  // the held-out experiment spec, if any
  std::string cost = "compute_ms";         // objective: success rate, then this cost
  double cost_ref = 200;                   // the cost that ties (ms: the budget; s: 60)
  int n_trials = 20;
  int64_t seed = 1;

  nlohmann::json to_json() const;  // canonical: every key, defaults filled in
  // The experiment judging `values` (the held-out spec when `held_out_set`).
  nlohmann::json trial_spec(const nlohmann::json& values, bool held_out_set,
                            const std::string& label) const;
  nlohmann::json space_json() const;  // the search space as the tuning child reads it
};

// Throws ApiError(unprocessable) naming the key and the limit.
StudyRequest parse_study_request(const nlohmann::json& body, const AdmissionLimits& limits,
                                 const StudyLimits& study_limits = {});

}  // namespace mpb::server

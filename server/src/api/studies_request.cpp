// POST /api/studies' body, checked whole before anything is stored (docs/tuning.md).
#include "studies_request.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "mpbench/backend/registry.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/server/api_error.hpp"

namespace mpb::server {

namespace {

using nlohmann::json;

[[noreturn]] void refuse_study(const std::string& message) {
  throw ApiError(ErrorCode::unprocessable, message);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void check_keys(const json& j, const std::string& where, const std::vector<std::string>& known) {
  for (const auto& [key, value] : j.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      refuse_study(where + "unknown key '" + key + "' (known: " + joined(known) + ")");
}

double number(const json& j, const std::string& where) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) refuse_study(where + " must be a number");
  return j.get<double>();
}

int64_t integer(const json& j, const std::string& key, int64_t fallback, int64_t lo, int64_t hi) {
  if (!j.contains(key)) return fallback;
  const json& v = j[key];
  if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() > hi)
    refuse_study("'" + key + "' must be an integer in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]");
  return v.get<int64_t>();
}

std::string text(const json& j, const std::string& key, const std::string& fallback) {
  if (!j.contains(key) || j[key].is_null()) return fallback;
  if (!j[key].is_string()) refuse_study("'" + key + "' must be a string");
  return j[key].get<std::string>();
}

std::string range_text(double lo, double hi) {
  auto f = [](double v) {
    json j = v;
    return j.dump();
  };
  std::string out("[");  // appended, not "[" + ...: GCC 12 warns (-Wrestrict) on that falsely
  out += f(lo);
  out += ", ";
  out += f(hi);
  out += "]";
  return out;
}

TunedParam tuned_param(const std::string& name, const json& j, const ParamSpec& s,
                       const std::string& where) {
  if (!j.is_object()) refuse_study(where + " must be an object ({} = its declared range)");
  TunedParam p;
  p.name = name;
  if (!s.choices.empty()) {
    check_keys(j, where + ": ", {"choices"});
    p.choices = s.choices;
    if (j.contains("choices")) {
      if (!j["choices"].is_array() || j["choices"].empty())
        refuse_study(where + ".choices must be a non-empty array of strings");
      p.choices.clear();
      for (const auto& c : j["choices"]) {
        if (!c.is_string() ||
            std::find(s.choices.begin(), s.choices.end(), c.get<std::string>()) == s.choices.end())
          refuse_study(where + ".choices: unknown choice " + c.dump() +
                       " (known: " + joined(s.choices) + ")");
        p.choices.push_back(c.get<std::string>());
      }
    }
    return p;
  }
  check_keys(j, where + ": ", {"low", "high", "log"});
  p.integer = s.integer;
  p.low = j.contains("low") ? number(j["low"], where + ".low") : s.min;
  p.high = j.contains("high") ? number(j["high"], where + ".high") : s.max;
  if (j.contains("log")) {
    if (!j["log"].is_boolean()) refuse_study(where + ".log must be true or false");
    p.log = j["log"].get<bool>();
  }
  if (!(p.low < p.high)) refuse_study(where + ": low must be below high");
  if (p.low < s.min || p.high > s.max)
    refuse_study(where + ": the range " + range_text(p.low, p.high) +
                 " leaves the declared range " + range_text(s.min, s.max));
  if (p.log && p.low <= 0) refuse_study(where + ": a log range needs low > 0");
  if (p.integer && std::ceil(p.low) > std::floor(p.high))
    refuse_study(where + ": the range " + range_text(p.low, p.high) + " holds no integer");
  return p;
}

bool in_range(const TunedParam& p, const json& v) {
  if (!p.choices.empty())
    return v.is_string() &&
           std::find(p.choices.begin(), p.choices.end(), v.get<std::string>()) != p.choices.end();
  if (!v.is_number()) return false;
  const double x = v.get<double>();
  return std::isfinite(x) && x >= p.low && x <= p.high && (!p.integer || x == std::round(x));
}

// The planner's default (or the spec's value) for `p`, moved into the tuned range.
json implicit_start(const TunedParam& p, const ParamSpec& s, const json& spec_value) {
  if (!p.choices.empty()) {
    if (in_range(p, spec_value)) return spec_value;
    const auto i = static_cast<size_t>(s.default_value);
    const std::string d = i < s.choices.size() ? s.choices[i] : p.choices.front();
    return in_range(p, d) ? json(d) : json(p.choices.front());
  }
  double v = spec_value.is_number() ? spec_value.get<double>() : s.default_value;
  v = std::clamp(v, p.low, p.high);
  if (p.integer)
    return static_cast<int64_t>(std::clamp(std::round(v), std::ceil(p.low), std::floor(p.high)));
  return v;
}

// Admits one judged experiment: it parses, and one parameter set's trials stay bounded.
ExperimentSpec admit(const json& spec, const std::string& where, const AdmissionLimits& limits,
                     const StudyLimits& study_limits) {
  auto parsed = parse_experiment_spec(spec, limits);
  if (!parsed) refuse_study(where + ": " + parsed.error().message);
  if (parsed->trial_count() > study_limits.max_trials_per_set)
    refuse_study(where + ": " + std::to_string(parsed->trial_count()) +
                 " trials per parameter set; a study may judge each on at most " +
                 std::to_string(study_limits.max_trials_per_set));
  return std::move(*parsed);
}

}  // namespace

StudyRequest parse_study_request(const json& body, const AdmissionLimits& limits,
                                 const StudyLimits& study_limits) {
  if (!body.is_object()) refuse_study("the body must be a study (a JSON object)");
  check_keys(body, "",
             {"name", "frontend", "backend", "params", "start", "spec", "held_out", "objective",
              "n_trials", "seed"});
  StudyRequest r;
  r.name = text(body, "name", r.name);
  if (r.name.empty() || r.name.size() > 200) refuse_study("'name' must have 1 to 200 characters");
  r.frontend = text(body, "frontend", "");
  if (r.frontend.empty()) refuse_study("'frontend' (the front-end to tune) is required");
  const auto frontends = known_frontend_names();
  if (std::find(frontends.begin(), frontends.end(), r.frontend) == frontends.end())
    refuse_study("'frontend': unknown front-end '" + r.frontend + "' (known: " + joined(frontends) +
                 ")");
  r.backend = text(body, "backend", "");
  const auto backends = known_backend_names();
  if (!r.backend.empty() &&
      std::find(backends.begin(), backends.end(), r.backend) == backends.end())
    refuse_study("'backend': unknown back-end '" + r.backend + "' (known: " + joined(backends) +
                 ")");

  const auto frontend_specs = frontend_params(r.frontend);
  if (!frontend_specs) refuse_study("'frontend': " + frontend_specs.error().message);
  ParamSpecs backend_specs;
  if (!r.backend.empty()) {
    auto specs = backend_params(r.backend);
    if (!specs) refuse_study("'backend': " + specs.error().message);
    backend_specs = std::move(*specs);
  }
  if (!body.contains("params") || !body["params"].is_object() || body["params"].empty())
    refuse_study(
        "'params' is required: an object naming the parameters to tune, e.g. "
        "{\"range\": {\"low\": 0.5, \"high\": 6, \"log\": true}} (a back-end's prefixed "
        "by its name: \"gcopter.rho\")");
  if (body["params"].size() > static_cast<size_t>(study_limits.max_params))
    refuse_study("'params': " + std::to_string(body["params"].size()) +
                 " parameters; a study tunes at most " + std::to_string(study_limits.max_params));
  std::vector<const ParamSpec*> declared;
  for (const auto& [name, value] : body["params"].items()) {
    const std::string where = "params." + name;
    // "range" is the front-end's; "PLANNER.range" names the planner, one of the study's pair.
    const auto dot = name.find('.');
    const std::string planner = dot == std::string::npos ? r.frontend : name.substr(0, dot);
    const std::string param = dot == std::string::npos ? name : name.substr(dot + 1);
    const bool of_backend = planner != r.frontend;
    if (of_backend && (r.backend.empty() || planner != r.backend))
      refuse_study(where + ": '" + planner + "' is not a planner of this study (frontend '" +
                   r.frontend + "'" + (r.backend.empty() ? "" : ", backend '" + r.backend + "'") +
                   "); tuning a back-end's parameters needs it as 'backend'");
    const ParamSpecs& specs = of_backend ? backend_specs : *frontend_specs;
    const auto it = std::find_if(specs.begin(), specs.end(),
                                 [&](const ParamSpec& s) { return s.name == param; });
    if (it == specs.end()) {
      std::vector<std::string> known;
      for (const auto& s : specs) known.push_back(s.name);
      refuse_study(where + ": " + planner + " has no parameter '" + param +
                   "' (known: " + (known.empty() ? std::string("none") : joined(known)) + ")");
    }
    for (const auto& other : r.params)
      if (other.planner == planner && other.param == param)
        refuse_study(where + ": " + planner + "'s '" + param + "' is already tuned as '" +
                     other.name + "'");
    TunedParam p = tuned_param(name, value, *it, where);
    p.planner = planner;
    p.param = param;
    p.of_backend = of_backend;
    r.params.push_back(std::move(p));
    declared.push_back(&*it);
  }

  if (!body.contains("spec") || !body["spec"].is_object())
    refuse_study(
        "'spec' is required: the experiment spec (map sets, problems, budget) each parameter "
        "set is judged on");
  r.spec = body["spec"];
  const json given_start = body.value("start", json::object());
  if (!given_start.is_object())
    refuse_study("'start' must be an object of tuned parameters' values");
  // The spec's own value of a tuned parameter (a malformed one is the spec parser's to name).
  auto spec_value = [&](const TunedParam& p) {
    const json group = r.spec.value(p.of_backend ? "backend_params" : "frontend_params", json());
    if (!group.is_object()) return json();
    const json mine = group.value(p.planner, json());
    return mine.is_object() ? mine.value(p.param, json()) : json();
  };
  for (const auto& [name, value] : given_start.items())
    if (std::none_of(r.params.begin(), r.params.end(),
                     [&](const TunedParam& p) { return p.name == name; }))
      refuse_study("start: '" + name + "' is not a tuned parameter");
  for (size_t i = 0; i < r.params.size(); ++i) {
    const TunedParam& p = r.params[i];
    if (given_start.contains(p.name)) {
      if (!in_range(p, given_start[p.name]))
        refuse_study("start." + p.name + ": " + given_start[p.name].dump() +
                     " lies outside the tuned " +
                     (p.choices.empty() ? "range " + range_text(p.low, p.high)
                                        : "choices (" + joined(p.choices) + ")"));
      r.start[p.name] = given_start[p.name];
    } else {
      r.start[p.name] = implicit_start(p, *declared[i], spec_value(p));
    }
  }

  if (body.contains("objective")) {
    const json& o = body["objective"];
    if (!o.is_object())
      refuse_study("'objective' must be an object, e.g. {\"cost\": \"compute_ms\"}");
    check_keys(o, "objective: ", {"cost"});
    r.cost = text(o, "cost", r.cost);
    if (r.cost != "compute_ms" && r.cost != "duration_s")
      refuse_study(
          "objective.cost must be 'compute_ms' or 'duration_s' (success rate always comes "
          "first)");
  }
  r.n_trials =
      static_cast<int>(integer(body, "n_trials", r.n_trials, 1, study_limits.max_n_trials));
  r.seed = integer(body, "seed", r.seed, 0, 2147483647);

  const ExperimentSpec judged =
      admit(r.trial_spec(r.start, false, r.name), "spec", limits, study_limits);
  if (static_cast<uint64_t>(judged.trial_count()) * static_cast<uint64_t>(r.n_trials) >
      limits.max_trials)
    refuse_study(
        "n_trials x trials per set = " + std::to_string(judged.trial_count() * r.n_trials) +
        " planning trials; the server's limit is " + std::to_string(limits.max_trials));
  r.cost_ref =
      r.cost == "duration_s" ? 60.0 : (judged.budget.iterations ? 200.0 : judged.budget.time_ms);
  if (body.contains("held_out") && !body["held_out"].is_null()) {
    if (!body["held_out"].is_object())
      refuse_study(
          "'held_out' must be an object: spec keys (maps, seed, problems_per_map) that "
          "replace the judged spec's");
    json merged = r.spec;
    for (const auto& [key, value] : body["held_out"].items()) merged[key] = value;
    r.held_out = merged;
    admit(r.trial_spec(r.start, true, r.name), "held_out", limits, study_limits);
  }
  return r;
}

json StudyRequest::trial_spec(const json& values, bool held_out_set,
                              const std::string& label) const {
  json s = held_out_set && held_out ? *held_out : spec;
  s["name"] = label;
  s["frontends"] = {frontend};
  s["backends"] = {backend.empty() ? std::string("gcopter") : backend};
  if (backend.empty()) s.erase("backend_params");
  const json tuned = planner_params(values);
  for (const auto& [group, planners] : tuned.items()) {
    json& to = s[group];
    if (!to.is_object()) to = json::object();  // the spec parser names a malformed one
    for (const auto& [planner, values_of_planner] : planners.items()) {
      json& mine = to[planner];
      if (mine.is_null()) mine = json::object();
      if (!mine.is_object()) continue;  // left for the spec parser to name
      for (const auto& [k, v] : values_of_planner.items()) mine[k] = v;
    }
  }
  // Judged without flying: the simulator decides nothing about planning success.
  s["simulate"] = false;
  return s;
}

json StudyRequest::planner_params(const json& values) const {
  json out = json::object();
  for (const auto& p : params)
    if (values.contains(p.name))
      out[p.of_backend ? "backend_params" : "frontend_params"][p.planner][p.param] = values[p.name];
  return out;
}

json StudyRequest::space_json() const {
  json out = json::array();
  for (const auto& p : params) {
    json j = {{"name", p.name}};
    if (!p.choices.empty()) {
      j["choices"] = p.choices;
    } else {
      j["low"] = p.low;
      j["high"] = p.high;
      j["integer"] = p.integer;
      j["log"] = p.log;
    }
    out.push_back(j);
  }
  return out;
}

json StudyRequest::to_json() const {
  json params_json = json::object();
  for (const auto& p : params) {
    if (!p.choices.empty())
      params_json[p.name] = {{"choices", p.choices}};
    else
      params_json[p.name] = {{"low", p.low}, {"high", p.high}, {"log", p.log}};
  }
  return {{"name", name},
          {"frontend", frontend},
          {"backend", backend.empty() ? json(nullptr) : json(backend)},
          {"params", params_json},
          {"start", start},
          {"spec", spec},
          {"held_out", held_out ? *held_out : json(nullptr)},
          {"objective", {{"cost", cost}}},
          {"n_trials", n_trials},
          {"seed", seed}};
}

}  // namespace mpb::server

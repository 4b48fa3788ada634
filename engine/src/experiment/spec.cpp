#include "mpbench/experiment/spec.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "mpbench/backend/registry.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/sim/sim_settings.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Small helpers that read one key and explain what was wrong with it.
class Reader {
 public:
  Reader(const json& j, std::string where) : j_(j), where_(std::move(where)) {}

  std::optional<std::string> check_keys(const std::set<std::string>& allowed) const {
    for (const auto& [key, value] : j_.items()) {
      (void)value;
      if (!allowed.count(key)) {
        std::string known;
        for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
        return where_ + "unknown key '" + key + "' (known: " + known + ")";
      }
    }
    return std::nullopt;
  }

  std::optional<std::string> number(const char* key, double lo, double hi, double& out,
                                    bool integer = false) const {
    if (!j_.contains(key)) return std::nullopt;
    const json& v = j_.at(key);
    if (!v.is_number()) return where_ + "'" + key + "' must be a number";
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      return where_ + "'" + key + "' must be in [" + num(lo) + ", " + num(hi) + "], got " +
             v.dump();
    if (integer && x != std::floor(x))
      return where_ + "'" + key + "' must be an integer, got " + v.dump();
    out = x;
    return std::nullopt;
  }

  template <typename Int>
  std::optional<std::string> integer(const char* key, double lo, double hi, Int& out) const {
    // A limit set above what Int holds (--max-maps 1e10) must not make the cast below overflow:
    // the top is Int's largest value, or for 64 bits the largest double below 2^63.
    const double top = static_cast<double>(std::numeric_limits<Int>::max());
    hi = std::min(hi, sizeof(Int) < 8 ? top : std::nextafter(top, 0.0));
    double x = static_cast<double>(out);
    if (auto e = number(key, lo, hi, x, true)) return e;
    out = static_cast<Int>(x);
    return std::nullopt;
  }

  std::optional<std::string> string(const char* key, std::string& out) const {
    if (!j_.contains(key)) return std::nullopt;
    if (!j_.at(key).is_string()) return where_ + "'" + key + "' must be a string";
    out = j_.at(key).get<std::string>();
    return std::nullopt;
  }

  std::optional<std::string> names(const char* key, const std::vector<std::string>& known,
                                   std::vector<std::string>& out) const {
    if (!j_.contains(key)) return where_ + "'" + key + "' is required";
    const json& v = j_.at(key);
    if (!v.is_array() || v.empty()) return where_ + "'" + key + "' must be a non-empty array";
    std::set<std::string> seen;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) return where_ + key + "[" + std::to_string(i) + "] must be a string";
      const std::string name = v[i].get<std::string>();
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        return where_ + key + "[" + std::to_string(i) + "]: unknown name '" + name +
               "' (known: " + list + ")";
      }
      if (!seen.insert(name).second) return where_ + key + ": '" + name + "' is listed twice";
      out.push_back(name);
    }
    return std::nullopt;
  }

 private:
  const json& j_;
  std::string where_;
};

// A generator parameter is a number or a [lo, hi] range inside the declared range.
std::optional<std::string> check_generator_params(const json& params, const ParamSpecs& specs,
                                                  const std::string& where) {
  if (!params.is_object()) return where + "params must be an object";
  for (const auto& [key, value] : params.items()) {
    const ParamSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name == key) spec = &s;
    if (!spec) {
      std::string known;
      for (const auto& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      return where + "params: unknown parameter '" + key + "' (known: " + known + ")";
    }
    // key named by an init-capture: clang before 16 cannot capture a structured binding
    auto in_range = [&, &name = key](const json& x) -> std::optional<std::string> {
      if (!x.is_number()) return where + "params: '" + name + "' must be a number or [lo, hi]";
      const double v = x.get<double>();
      if (!std::isfinite(v) || v < spec->min || v > spec->max)
        return where + "params: '" + name + "' must be in [" + num(spec->min) + ", " +
               num(spec->max) + "], got " + x.dump();
      return std::nullopt;
    };
    if (value.is_array()) {
      if (value.size() != 2) return where + "params: '" + key + "' range must be [lo, hi]";
      if (auto e = in_range(value[0])) return e;
      if (auto e = in_range(value[1])) return e;
      if (value[0].get<double>() > value[1].get<double>())
        return where + "params: '" + key + "' range must have lo <= hi";
    } else if (auto e = in_range(value)) {
      return e;
    }
  }
  return std::nullopt;
}

// Map sets that list their maps ("file": paths, "db": ids): the list is required and non-empty,
// each entry passes `take` (nothing, or what is wrong with it), generator parameters do not
// apply, and a given count must equal the list's length.
template <typename Take>
std::optional<std::string> parse_listed_set(const json& j, const std::string& where,
                                            const std::string& key, const std::string& list_is,
                                            const std::string& params_apply_to, Take take,
                                            int& count) {
  if (!j.contains(key) || !j[key].is_array() || j[key].empty())
    return where + "'" + key + "' must be a non-empty array of " + list_is;
  for (const auto& entry : j[key])
    if (auto bad = take(entry)) return where + "'" + key + "' entries must be " + *bad;
  if (j.contains("params")) return where + "'params' does not apply to " + params_apply_to;
  count = static_cast<int>(j[key].size());
  if (j.contains("count") && (!j["count"].is_number_integer() || j["count"] != count))
    return where + "'count' must equal the number of " + key;
  return std::nullopt;
}

std::optional<std::string> parse_map_set(const json& j, size_t index, const AdmissionLimits& limits,
                                         MapSetSpec& out) {
  const std::string where = "maps[" + std::to_string(index) + "]: ";
  if (!j.is_object()) return where + "must be an object";
  Reader r(j, where);
  if (j.contains("kind") && j["kind"] == "real") {
    out.kind = "real";
    if (auto e = parse_real_set(j, where, out.real)) return e;
    out.count = 1;
    return r.integer("count", 1, static_cast<double>(limits.max_maps), out.count);
  }
  if (auto e = r.check_keys({"kind", "count", "params", "files", "ids"})) return e;
  if (!j.contains("kind")) return where + "'kind' is required";
  if (auto e = r.string("kind", out.kind)) return e;
  if (j.contains("ids") && out.kind != "db") return where + "'ids' only applies to kind 'db'";
  if (j.contains("files") && out.kind != "file")
    return where + "'files' only applies to kind 'file'";
  if (out.kind == "db")
    return parse_listed_set(
        j, where, "ids", "map ids", "stored maps",
        [&](const json& id) -> std::optional<std::string> {
          if (!id.is_number_integer() || id.get<int64_t>() < 1)
            return "positive integers, got " + id.dump();
          out.ids.push_back(id.get<int64_t>());
          return std::nullopt;
        },
        out.count);
  if (out.kind == "file")
    return parse_listed_set(
        j, where, "files", ".mpmap paths", "stored map files",
        [&](const json& f) -> std::optional<std::string> {
          if (!f.is_string()) return std::string("strings");
          out.files.push_back(f.get<std::string>());
          return std::nullopt;
        },
        out.count);
  auto specs = generator_params(out.kind);
  if (!specs) return where + specs.error().message;
  out.count = 1;
  if (auto e = r.integer("count", 1, static_cast<double>(limits.max_maps), out.count)) return e;
  if (j.contains("params")) {
    if (auto e = check_generator_params(j["params"], *specs, where)) return e;
    out.params = j["params"];
  }
  return std::nullopt;
}

// Per-planner parameter objects: keys must be planners of the spec, values valid parameters.
template <typename MakeFn>
std::optional<std::string> check_planner_params(const json& j, const char* key,
                                                const std::vector<std::string>& chosen, MakeFn make,
                                                json& out) {
  if (!j.contains(key)) return std::nullopt;
  const json& v = j.at(key);
  if (!v.is_object()) return std::string("'") + key + "' must be an object of planner -> params";
  for (const auto& [name, params] : v.items()) {
    if (std::find(chosen.begin(), chosen.end(), name) == chosen.end())
      return std::string(key) + ": '" + name + "' is not among the chosen planners";
    auto made = make(name, params);
    if (!made) return std::string(key) + "." + made.error().message;
  }
  out = v;
  return std::nullopt;
}

}  // namespace

int64_t ExperimentSpec::map_count() const {
  int64_t n = 0;
  for (const auto& m : maps) n += m.count;
  return n;
}

int64_t ExperimentSpec::trial_count() const {
  uint64_t n = static_cast<uint64_t>(map_count());
  for (const uint64_t factor :
       {static_cast<uint64_t>(problems_per_map), static_cast<uint64_t>(frontends.size()),
        static_cast<uint64_t>(backends.size())})
    n = saturating_mul(n, factor);
  return static_cast<int64_t>(std::min<uint64_t>(n, INT64_MAX));
}

nlohmann::json ExperimentSpec::to_json() const {
  json maps_json = json::array();
  for (const auto& m : maps) {
    json e{{"kind", m.kind}, {"count", m.count}};
    if (m.kind == "real")
      e.update(mpb::to_json(m.real));
    else if (m.kind == "file")
      e["files"] = m.files;
    else if (m.kind == "db")
      e["ids"] = m.ids;
    else
      e["params"] = m.params;
    maps_json.push_back(e);
  }
  json j{{"name", name},
         {"seed", seed},
         {"maps", maps_json},
         {"problems_per_map", problems_per_map},
         {"frontends", frontends},
         {"backends", backends},
         {"frontend_params", frontend_params},
         {"backend_params", backend_params},
         {"robot", mpb::to_json(robot)},
         {"resolution", resolution},
         {"inflation", inflation},
         {"goal_threshold", goal_threshold},
         {"min_problem_distance", min_problem_distance},
         {"simulate", simulate},
         {"simulation", sim_options_to_json(simulation)},
         {"threads", threads}};
  if (budget.iterations)
    j["budget_iters"] = *budget.iterations;
  else
    j["budget_ms"] = budget.time_ms;
  return j;
}

Result<ExperimentSpec> parse_experiment_spec(const nlohmann::json& j,
                                             const AdmissionLimits& limits) {
  auto fail = [](std::string message) -> Result<ExperimentSpec> {
    return Error{"invalid_spec", std::move(message)};
  };
  if (!j.is_object()) return fail("the experiment spec must be a JSON object");
  if (auto bad = limits.invalid()) return invalid_argument("admission limits: " + *bad);
  ExperimentSpec spec;
  spec.limits = limits;
  Reader r(j, "");
  if (auto e = r.check_keys({"name", "seed", "maps", "problems_per_map", "frontends", "backends",
                             "frontend_params", "backend_params", "robot", "resolution",
                             "inflation", "goal_threshold", "min_problem_distance", "budget_ms",
                             "budget_iters", "simulate", "simulation", "threads"}))
    return fail(*e);
  if (auto e = r.string("name", spec.name)) return fail(*e);
  if (spec.name.empty() || spec.name.size() > 200)
    return fail("'name' must be 1 to 200 characters");
  if (auto e = r.integer("seed", 0, static_cast<double>(kMaxSeed), spec.seed)) return fail(*e);

  if (!j.contains("maps") || !j["maps"].is_array() || j["maps"].empty())
    return fail("'maps' must be a non-empty array of map sets");
  // Counted in 64 bits and checked set by set, so no number of sets can wrap the total.
  uint64_t maps = 0;
  for (size_t i = 0; i < j["maps"].size(); ++i) {
    MapSetSpec m;
    if (auto e = parse_map_set(j["maps"][i], i, limits, m)) return fail(*e);
    maps += static_cast<uint64_t>(m.count);
    if (auto s = admit_count("maps (after maps[" + std::to_string(i) + "])", "max_maps", maps,
                             limits.max_maps);
        !s)
      return s.error();
    spec.maps.push_back(std::move(m));
  }
  if (auto e = r.integer("problems_per_map", 1, static_cast<double>(limits.max_problems_per_map),
                         spec.problems_per_map))
    return fail(*e);
  if (auto e = r.names("frontends", known_frontend_names(), spec.frontends)) return fail(*e);
  if (auto e = r.names("backends", known_backend_names(), spec.backends)) return fail(*e);
  if (auto e = check_planner_params(
          j, "frontend_params", spec.frontends,
          [](const std::string& n, const json& p) { return make_frontend(n, p); },
          spec.frontend_params))
    return fail(*e);
  if (auto e = check_planner_params(
          j, "backend_params", spec.backends,
          [](const std::string& n, const json& p) { return make_backend(n, p); },
          spec.backend_params))
    return fail(*e);
  if (j.contains("robot"))
    if (auto e = robot_limits_from_json(j["robot"], spec.robot)) return fail(*e);
  if (auto e = r.number("resolution", 0.02, 1.0, spec.resolution)) return fail(*e);
  if (auto e = r.number("inflation", 0.0, 2.0, spec.inflation)) return fail(*e);
  if (auto e = r.number("goal_threshold", 0.0, 10.0, spec.goal_threshold)) return fail(*e);
  if (auto e = r.number("min_problem_distance", 0.0, 1000.0, spec.min_problem_distance))
    return fail(*e);
  if (j.contains("budget_ms") && j.contains("budget_iters"))
    return fail("give either 'budget_ms' or 'budget_iters', not both");
  if (auto e = r.number("budget_ms", 1.0, limits.max_budget_ms, spec.budget.time_ms))
    return fail(*e);
  if (j.contains("budget_iters")) {
    int64_t iters = 0;
    if (auto e = r.integer("budget_iters", 1, static_cast<double>(limits.max_budget_iters), iters))
      return fail(*e);
    spec.budget.iterations = iters;
  }
  if (j.contains("simulate")) {
    if (!j["simulate"].is_boolean()) return fail("'simulate' must be true or false");
    spec.simulate = j["simulate"].get<bool>();
  }
  if (j.contains("simulation")) {
    auto simulation = parse_sim_options(j["simulation"]);
    if (!simulation) return fail(simulation.error().message);
    spec.simulation = *simulation;
  }
  if (auto e = r.integer("threads", 0, 256, spec.threads)) return fail(*e);
  if (auto s = admit_count("trials (maps x problems x front-ends x back-ends)", "max_trials",
                           static_cast<uint64_t>(spec.trial_count()), limits.max_trials);
      !s)
    return s.error();
  // Every grid a generated map implies, at the largest box its parameters allow (a real set's,
  // at its crop size). Stored maps (files, database ids) are admitted when they are loaded
  // (prepare_map), by the same rule.
  for (size_t i = 0; i < spec.maps.size(); ++i) {
    const MapSetSpec& m = spec.maps[i];
    if (m.kind == "file" || m.kind == "db") continue;
    // A real set's maps are crops of its scan at the crop size.
    auto size = m.kind == "real" ? Result<Eigen::Vector3d>(m.real.size)
                                 : generated_size_bound(m.kind, m.params);
    if (!size) return fail("maps[" + std::to_string(i) + "]: " + size.error().message);
    if (auto s = admit_map("maps[" + std::to_string(i) + "]", Eigen::Vector3d::Zero(), *size,
                           spec.map_grids(), limits);
        !s)
      return s.error();
  }
  return spec;
}

Result<ExperimentSpec> parse_experiment_spec_text(const std::string& text,
                                                  const AdmissionLimits& limits) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    return Error{"invalid_json", std::string("the experiment spec is not valid JSON: ") + e.what()};
  }
  return parse_experiment_spec(j, limits);
}

}  // namespace mpb

#include "mpbench/frontend/external.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>

#include "external_protocol.hpp"
#include "mpbench/frontend/external_session.hpp"
#include "mpbench/frontend/registry.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

constexpr size_t kMaxPlanners = 64;

struct Registered {
  std::mutex mutex;
  bool loaded = false;
  std::string file;
  std::vector<ExternalPlanner> planners;
};
Registered& registered() {
  static Registered r;
  return r;
}

Result<ParamSpec> parse_param(const json& j, const std::string& where) {
  if (!j.is_object()) return invalid_argument(where + ": a parameter must be an object");
  ParamSpec s;
  for (const auto& [key, value] : j.items())
    if (key != "name" && key != "default" && key != "min" && key != "max" && key != "help" &&
        key != "integer" && key != "choices")
      return invalid_argument(where + ": unknown key '" + key + "'");
  if (!j.contains("name") || !j["name"].is_string() ||
      !std::regex_match(j["name"].get<std::string>(), std::regex("[A-Za-z_][A-Za-z0-9_]{0,63}")))
    return invalid_argument(where + ": 'name' must be an identifier");
  s.name = j["name"].get<std::string>();
  const std::string at = where + " '" + s.name + "'";
  s.help = j.value("help", "");
  if (j.contains("choices")) {
    const json& c = j["choices"];
    if (!c.is_array() || c.empty()) return invalid_argument(at + ": 'choices' must be a list");
    for (const auto& item : c) {
      if (!item.is_string()) return invalid_argument(at + ": choices must be strings");
      s.choices.push_back(item.get<std::string>());
    }
    const json d = j.value("default", json(s.choices.front()));
    auto it = d.is_string() ? std::find(s.choices.begin(), s.choices.end(), d.get<std::string>())
                            : s.choices.end();
    if (it == s.choices.end())
      return invalid_argument(at + ": 'default' must be one of the choices");
    s.default_value = static_cast<double>(it - s.choices.begin());
    s.max = static_cast<double>(s.choices.size() - 1);
    s.integer = true;
    return s;
  }
  for (const char* key : {"default", "min", "max"})
    if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>()))
      return invalid_argument(at + ": '" + key + "' must be a number");
  s.default_value = j["default"].get<double>();
  s.min = j["min"].get<double>();
  s.max = j["max"].get<double>();
  const json integer = j.value("integer", json(false));
  if (!integer.is_boolean()) return invalid_argument(at + ": 'integer' must be true or false");
  s.integer = integer.get<bool>();
  if (!(s.min <= s.default_value && s.default_value <= s.max))
    return invalid_argument(at + ": needs min <= default <= max");
  if (s.integer && s.default_value != std::floor(s.default_value))
    return invalid_argument(at + ": an integer's default must be an integer");
  return s;
}

Result<double> parse_ms(const json& j, const char* key, double fallback, double max,
                        const std::string& where) {
  if (!j.contains(key)) return fallback;
  const json& v = j[key];
  if (!v.is_number() || !(v.get<double>() >= 0) || v.get<double>() > max)
    return invalid_argument(where + ": '" + key + "' must be in [0, " +
                            std::to_string(static_cast<long long>(max)) + "] ms");
  return v.get<double>();
}

Result<ExternalPlanner> parse_planner(const json& j, const std::string& base_dir, size_t index) {
  std::string where = "planners[" + std::to_string(index) + "]";
  if (!j.is_object()) return invalid_argument(where + ": must be an object");
  for (const auto& [key, value] : j.items())
    if (key != "name" && key != "kind" && key != "command" && key != "directory" &&
        key != "params" && key != "grace_ms" && key != "startup_ms" &&
        key != "iteration_timeout_ms" && key != "timeout_ms" && key != "corridor" &&
        key != "description")
      return invalid_argument(where + ": unknown key '" + key + "'");
  ExternalPlanner p;
  if (!j.contains("name") || !j["name"].is_string() ||
      !std::regex_match(j["name"].get<std::string>(), std::regex("[a-z][a-z0-9_-]{0,39}")))
    return invalid_argument(where +
                            ": 'name' must be 1-40 characters a-z, 0-9, '_' or '-', "
                            "starting with a letter");
  p.name = j["name"].get<std::string>();
  where += " (" + p.name + ")";
  const json kind = j.value("kind", json("frontend"));
  if (kind != "frontend" && kind != "backend")
    return invalid_argument(where + ": 'kind' must be frontend or backend");
  p.kind = kind.get<std::string>();
  const bool backend = p.kind == "backend";
  for (const char* key : {"grace_ms", "iteration_timeout_ms"})
    if (backend && j.contains(key))
      return invalid_argument(where + ": '" + key + "' is for front-ends (back-ends: timeout_ms)");
  for (const char* key : {"timeout_ms", "corridor"})
    if (!backend && j.contains(key))
      return invalid_argument(where + ": '" + key + "' is for back-ends");
  const json corridor = j.value("corridor", json(false));
  if (!corridor.is_boolean()) return invalid_argument(where + ": 'corridor' must be true or false");
  p.corridor = corridor.get<bool>();
  const json command = j.value("command", json());
  if (!command.is_array() || command.empty() || command.size() > 256)
    return invalid_argument(where + ": 'command' must be a non-empty list of strings (argv)");
  for (const auto& a : command) {
    if (!a.is_string() || a.get<std::string>().empty())
      return invalid_argument(where + ": 'command' must be a non-empty list of strings (argv)");
    p.command.push_back(a.get<std::string>());
  }
  const std::filesystem::path dir = j.value("directory", ".");
  std::filesystem::path where_to =
      (dir.is_absolute() ? dir : std::filesystem::path(base_dir) / dir).lexically_normal();
  if (!where_to.has_filename() && where_to != where_to.root_path())
    where_to = where_to.parent_path();  // "/base/." is "/base/": no trailing slash
  p.directory = where_to.string();
  if (j.contains("params")) {
    const json& params = j["params"];
    if (!params.is_array() || params.size() > 64)
      return invalid_argument(where + ": 'params' must be a list of at most 64 parameters");
    for (size_t k = 0; k < params.size(); ++k) {
      auto s = parse_param(params[k], where + " params[" + std::to_string(k) + "]");
      if (!s) return s.error();
      for (const auto& other : p.params)
        if (other.name == s->name)
          return invalid_argument(where + ": parameter '" + s->name + "' twice");
      p.params.push_back(std::move(*s));
    }
  }
  auto grace = parse_ms(j, "grace_ms", p.grace_ms, 600000, where);
  auto startup = parse_ms(j, "startup_ms", p.startup_ms, 600000, where);
  auto iteration = parse_ms(j, "iteration_timeout_ms", p.iteration_timeout_ms, 3600000, where);
  auto timeout = parse_ms(j, "timeout_ms", p.timeout_ms, 3600000, where);
  for (auto* r : {&grace, &startup, &iteration, &timeout})
    if (!*r) return r->error();
  p.grace_ms = *grace;
  p.startup_ms = *startup;
  p.iteration_timeout_ms = *iteration;
  p.timeout_ms = *timeout;
  return p;
}

class ExternalFrontEnd : public FrontEnd {
 public:
  ExternalFrontEnd(const ExternalPlanner& planner, json params)
      : planner_(planner), params_(std::move(params)) {}

  FrontEndResult plan(const FrontEndRequest& request) override {
    if (auto failed = check_request(request)) return *failed;
    external::Session& s = external::session_of(planner_.name);
    if (auto failed = s.prepare(planner_, *request.map)) return failure(*failed);
    const int64_t id = s.next_id();
    // A wall-clock budget is enforced: the answer is due within it plus the grace period. An
    // iteration budget has no time, so the planner gets iteration_timeout_ms.
    const double limit_ms = request.budget.iterations ? planner_.iteration_timeout_ms
                                                      : request.budget.time_ms + planner_.grace_ms;
    const external::Exchange x =
        s.exchange(external::plan_message(id, s.map_id(), request, params_).dump(), limit_ms);
    if (x.failure) {
      FrontEndResult r = failure(*x.failure);
      r.roundtrip_ms = x.roundtrip_ms;
      return r;
    }
    FrontEndResult r = external::parse_result(x.line, id);
    r.roundtrip_ms = x.roundtrip_ms;
    if (r.status == FrontEndStatus::protocol_error) {
      s.drop();
      return r;
    }
    if (r.success())
      if (auto bad = invalid_path_reason(request, r.path)) {
        r.status = FrontEndStatus::invalid_path;
        r.reason = *bad;
      }
    return r;
  }

 private:
  static FrontEndResult failure(const external::Failure& f) {
    FrontEndResult r;
    switch (f.kind) {
      case external::Failure::Kind::crash:
        r.status = FrontEndStatus::crash;
        break;
      case external::Failure::Kind::timeout:
        r.status = FrontEndStatus::timeout;
        break;
      case external::Failure::Kind::protocol_error:
        r.status = FrontEndStatus::protocol_error;
        break;
    }
    r.reason = f.reason;
    return r;
  }

  const ExternalPlanner& planner_;
  json params_;
};

}  // namespace

const ExternalPlanner* find_external_planner(const std::string& name, const std::string& kind) {
  auto& r = registered();
  std::lock_guard lock(r.mutex);
  for (const auto& p : r.planners)
    if (p.name == name && p.kind == kind) return &p;  // never erased once loaded: stays valid
  return nullptr;
}

std::vector<std::string> external_planner_names(const std::string& kind) {
  auto& r = registered();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& p : r.planners)
    if (p.kind == kind) out.push_back(p.name);
  return out;
}

Result<std::vector<ExternalPlanner>> parse_planners(const json& j, const std::string& base_dir) {
  if (!j.is_object() || !j.contains("planners") || !j["planners"].is_array())
    return invalid_argument("a planners file is {\"planners\": [...]} (docs/planners.md)");
  for (const auto& [key, value] : j.items())
    if (key != "planners" && key != "protocol")
      return invalid_argument("planners file: unknown key '" + key + "'");
  if (j.contains("protocol") && j["protocol"] != kPlannerProtocolVersion)
    return invalid_argument("planners file: protocol must be " +
                            std::to_string(kPlannerProtocolVersion));
  const json& list = j["planners"];
  if (list.size() > kMaxPlanners)
    return invalid_argument("a planners file may declare at most " + std::to_string(kMaxPlanners) +
                            " planners");
  std::vector<ExternalPlanner> out;
  for (size_t k = 0; k < list.size(); ++k) {
    auto p = parse_planner(list[k], base_dir, k);
    if (!p) return p.error();
    for (const auto& other : out)
      if (other.name == p->name)
        return invalid_argument("planner '" + p->name + "' declared twice");
    out.push_back(std::move(*p));
  }
  return out;
}

Status load_planners_file(const std::string& path, const std::vector<std::string>& reserved) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(path, ec);
  std::ifstream in(path);
  if (ec || !in) return Error{"io", "cannot read planners file " + path};
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Error{"parse", "planners file " + path + " is not JSON"};
  auto planners = parse_planners(j, absolute.parent_path().string());
  if (!planners) return Error{planners.error().code, path + ": " + planners.error().message};
  auto builtin = frontend_names();
  builtin.insert(builtin.end(), reserved.begin(), reserved.end());
  for (const auto& p : *planners)
    if (std::find(builtin.begin(), builtin.end(), p.name) != builtin.end())
      return invalid_argument(path + ": '" + p.name + "' is a built-in planner's name");
  auto& r = registered();
  std::lock_guard lock(r.mutex);
  if (r.loaded) return invalid_argument("a planners file is loaded once, at start");
  r.loaded = true;
  r.file = absolute.lexically_normal().string();
  r.planners = std::move(*planners);
  return Ok{};
}

const std::string& planners_file_path() {
  return registered().file;
}

std::vector<std::string> external_frontend_names() {
  return external_planner_names("frontend");
}

bool is_external_frontend(const std::string& name) {
  return find_external_planner(name, "frontend") != nullptr;
}

Result<ParamSpecs> external_frontend_params(const std::string& name) {
  const ExternalPlanner* p = find_external_planner(name, "frontend");
  if (!p) return invalid_argument("unknown external planner '" + name + "'");
  return p->params;
}

Result<std::unique_ptr<FrontEnd>> make_external_frontend(const std::string& name,
                                                         const json& params) {
  const ExternalPlanner* p = find_external_planner(name, "frontend");
  if (!p) return invalid_argument("unknown external planner '" + name + "'");
  auto values = resolve_params(p->params, params, name);
  if (!values) return values.error();
  return std::unique_ptr<FrontEnd>(std::make_unique<ExternalFrontEnd>(*p, values->to_json()));
}

}  // namespace mpb

#include "mpbench/core/params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mpb {
namespace {

const ParamSpec* find_spec(const ParamSpecs& specs, std::string_view name) {
  for (const auto& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}

std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

double ParamValues::get(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error("parameter '" + std::string(name) + "' was not declared");
  return it->second;
}

const std::string& ParamValues::get_choice(std::string_view name) const {
  const ParamSpec* spec = find_spec(owned_specs_, name);
  if (!spec || spec->choices.empty())
    throw std::logic_error("parameter '" + std::string(name) + "' is not a choice");
  return spec->choices.at(static_cast<size_t>(get(name)));
}

void ParamValues::set(std::string_view name, double value) {
  auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error("parameter '" + std::string(name) + "' was not declared");
  it->second = value;
}

nlohmann::json ParamValues::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& spec : owned_specs_) {
    double v = values_.at(spec.name);
    if (!spec.choices.empty())
      j[spec.name] = spec.choices.at(static_cast<size_t>(v));
    else if (spec.integer)
      j[spec.name] = static_cast<int64_t>(v);
    else
      j[spec.name] = v;
  }
  return j;
}

Result<ParamValues> resolve_params(const ParamSpecs& specs, const nlohmann::json& given,
                                   std::string_view context) {
  const std::string where(context);
  if (!given.is_null() && !given.is_object())
    return invalid_argument(where + ": parameters must be a JSON object");
  ParamValues out;
  out.owned_specs_ = specs;
  for (const auto& spec : specs) out.values_[spec.name] = spec.default_value;
  if (given.is_null()) return out;
  for (const auto& [key, value] : given.items()) {
    const ParamSpec* spec = find_spec(specs, key);
    if (!spec) {
      std::string known;
      for (const auto& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      return invalid_argument(where + ": unknown parameter '" + key + "'" +
                              (known.empty() ? " (it takes none)" : " (known: " + known + ")"));
    }
    if (!spec->choices.empty()) {
      if (!value.is_string()) return invalid_argument(where + ": '" + key + "' must be a string");
      auto it = std::find(spec->choices.begin(), spec->choices.end(), value.get<std::string>());
      if (it == spec->choices.end()) {
        std::string options;
        for (const auto& c : spec->choices) options += (options.empty() ? "" : ", ") + c;
        return invalid_argument(where + ": '" + key + "' must be one of " + options + ", got '" +
                                value.get<std::string>() + "'");
      }
      out.values_[spec->name] = static_cast<double>(it - spec->choices.begin());
      continue;
    }
    if (!value.is_number()) return invalid_argument(where + ": '" + key + "' must be a number");
    double v = value.get<double>();
    if (!std::isfinite(v) || v < spec->min || v > spec->max)
      return invalid_argument(where + ": '" + key + "' must be in [" + format_number(spec->min) +
                              ", " + format_number(spec->max) + "], got " + value.dump());
    if (spec->integer && v != std::floor(v))
      return invalid_argument(where + ": '" + key + "' must be an integer, got " + value.dump());
    out.values_[spec->name] = v;
  }
  return out;
}

nlohmann::json describe_params(const ParamSpecs& specs) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& s : specs) {
    nlohmann::json j{{"name", s.name}, {"help", s.help}, {"integer", s.integer}};
    if (s.choices.empty()) {
      j["default"] = s.default_value;
      j["min"] = s.min;
      j["max"] = s.max;
    } else {
      j["choices"] = s.choices;
      j["default"] = s.choices.at(static_cast<size_t>(s.default_value));
    }
    arr.push_back(j);
  }
  return arr;
}

}  // namespace mpb

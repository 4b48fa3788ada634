#pragma once
// Named, documented, range-checked parameters (OMPL's declareParam, Ceres' Options::IsValid).
// Each planner, back-end and generator declares its knobs once as ParamSpecs; JSON parsing,
// validation, the CLI's --param, the API's error messages, the docs and the web form all come
// from that one list.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"

namespace mpb {

struct ParamSpec {
  std::string name;
  double default_value = 0;
  double min = 0;    // inclusive
  double max = 0;    // inclusive
  std::string help;  // one line: unit and what it controls
  bool integer = false;
  std::vector<std::string> choices;  // non-empty: a string parameter; value = index of choice
};
using ParamSpecs = std::vector<ParamSpec>;

// Resolved values: every declared name has a value (given or default).
class ParamValues {
 public:
  double get(std::string_view name) const;
  int get_int(std::string_view name) const { return static_cast<int>(get(name)); }
  // For a choice parameter: the chosen string.
  const std::string& get_choice(std::string_view name) const;
  void set(std::string_view name, double value);
  nlohmann::json to_json() const;  // choices as strings, integers as integers

 private:
  friend Result<ParamValues> resolve_params(const ParamSpecs&, const nlohmann::json&,
                                            std::string_view);
  const ParamSpecs* specs_ = nullptr;
  ParamSpecs owned_specs_;
  std::map<std::string, double, std::less<>> values_;
};

// `given` must be an object (or null = all defaults). Errors name the context and the key:
// "rrtstar: unknown parameter 'range2'", "mpl: 'dt' must be in [0.05, 2], got 5".
Result<ParamValues> resolve_params(const ParamSpecs& specs, const nlohmann::json& given,
                                   std::string_view context);

// JSON description of the specs (name, default, min, max, help, integer, choices) for docs, the
// API and the web form.
nlohmann::json describe_params(const ParamSpecs& specs);

}  // namespace mpb

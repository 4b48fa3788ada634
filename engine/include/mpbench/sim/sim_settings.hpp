#pragma once
// The experiment spec's "simulation" object: the simulator's switchable effects, each declared
// once (name, field, range, unit and source) in sim_settings.cpp. The JSON parser, the
// canonical spec JSON, GET /api/planners-style descriptions and docs/simulator.md's table all
// come from that list.
//   "simulation": {"control_rate_hz": 100, "motor_time_constant_s": 0.05, "gust_force_n": 1.5}
#include <nlohmann/json.hpp>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/sim/simulator.hpp"

namespace mpb {

// Every spec-settable option with its default, range and help (a choice for "controller").
ParamSpecs sim_param_specs();

// `j` null or absent keys: defaults. Errors name the key: "simulation: 'control_rate_hz' must
// be in [1, 100000], got 0", "simulation: unknown parameter 'rate'", and the options' own
// consistency checks ("simulation: control_rate_hz must divide physics_rate_hz ...").
Result<SimOptions> parse_sim_options(const nlohmann::json& j);

// The first spec-settable option outside its declared range, as "name must be in [lo, hi], got
// v"; SimOptions::invalid() uses it, so the table is the only place that states the ranges.
std::optional<std::string> sim_option_out_of_range(const SimOptions& options);

// Every spec-settable option, defaults filled in; parse_sim_options(to_json(o)) == o.
nlohmann::json sim_options_to_json(const SimOptions& options);

}  // namespace mpb

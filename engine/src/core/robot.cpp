#include "mpbench/core/robot.hpp"

#include <cmath>
#include <sstream>

namespace mpb {
namespace {

std::optional<std::string> check_range(const char* name, double v, double lo, double hi,
                                       bool open_lo) {
  bool bad = !std::isfinite(v) || v > hi || (open_lo ? v <= lo : v < lo);
  if (!bad) return std::nullopt;
  std::ostringstream os;
  os << name << " must be in " << (open_lo ? "(" : "[") << lo << ", " << hi << "], got " << v;
  return os.str();
}

}  // namespace

std::optional<std::string> RobotLimits::invalid() const {
  if (auto e = check_range("radius", radius, 0, 5, true)) return e;
  if (auto e = check_range("v_max", v_max, 0, 50, true)) return e;
  if (auto e = check_range("a_max", a_max, 0, 50, true)) return e;
  if (auto e = check_range("mass", mass, 0, 100, true)) return e;
  if (auto e = check_range("max_thrust", max_thrust, 0, 10000, true)) return e;
  if (auto e = check_range("min_thrust", min_thrust, 0, max_thrust, false)) return e;
  if (auto e = check_range("gravity", gravity, 0, 100, true)) return e;
  if (max_thrust <= mass * gravity)
    return "max_thrust must exceed mass * gravity (the robot must hover)";
  return std::nullopt;
}

std::optional<std::string> robot_limits_from_json(const nlohmann::json& j, RobotLimits& out) {
  if (j.is_null()) return std::nullopt;
  if (!j.is_object()) return "robot: must be a JSON object";
  RobotLimits r = out;
  for (const auto& [key, value] : j.items()) {
    double* field = key == "radius"       ? &r.radius
                    : key == "v_max"      ? &r.v_max
                    : key == "a_max"      ? &r.a_max
                    : key == "mass"       ? &r.mass
                    : key == "max_thrust" ? &r.max_thrust
                    : key == "min_thrust" ? &r.min_thrust
                    : key == "gravity"    ? &r.gravity
                                          : nullptr;
    if (!field) return "robot: unknown key '" + key + "'";
    if (!value.is_number()) return "robot: '" + key + "' must be a number";
    *field = value.get<double>();
  }
  if (auto e = r.invalid()) return "robot: " + *e;
  out = r;
  return std::nullopt;
}

nlohmann::json to_json(const RobotLimits& r) {
  return {{"radius", r.radius},  {"v_max", r.v_max},           {"a_max", r.a_max},
          {"mass", r.mass},      {"max_thrust", r.max_thrust}, {"min_thrust", r.min_thrust},
          {"gravity", r.gravity}};
}

}  // namespace mpb

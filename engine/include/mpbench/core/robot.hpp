#pragma once
// The robot every planner and the simulator share. Defaults are the paper's (section V-A).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace mpb {

struct RobotLimits {
  double radius = 0.2;       // m; the robot is a sphere for collision checks and ECS
  double v_max = 3.0;        // m/s
  double a_max = 2.0;        // m/s^2
  double mass = 1.5;         // kg
  double max_thrust = 31.0;  // N, total of the four rotors
  double min_thrust = 0.0;   // N, total; rotors cannot push downwards
  double gravity = 9.81;     // m/s^2

  // "v_max must be in (0, 50], got -1" or nothing.
  std::optional<std::string> invalid() const;
};

// Reads the keys present in `j` over the defaults; unknown keys and bad values are errors.
std::optional<std::string> robot_limits_from_json(const nlohmann::json& j, RobotLimits& out);
nlohmann::json to_json(const RobotLimits& limits);

}  // namespace mpb

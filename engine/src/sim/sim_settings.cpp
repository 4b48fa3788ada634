#include "mpbench/sim/sim_settings.hpp"

#include <cmath>
#include <sstream>

namespace mpb {
namespace {

using json = nlohmann::json;

struct NumberRow {
  const char* name;
  double SimOptions::*field;
  double min, max;
  const char* help;  // unit; what it does; where the default comes from
};

// The spec's simulation settings. Defaults are SimOptions' in-class values.
const NumberRow kRows[] = {
    {"physics_rate_hz", &SimOptions::physics_rate_hz, 200, 100000,
     "Hz; rigid-body RK4 and attitude loop (kr_mav_control simulator: rate/simulation 1000)"},
    {"control_rate_hz", &SimOptions::control_rate_hz, 1, 100000,
     "Hz; position loop on odometry, command held in between (rate/odom 100); must divide "
     "physics_rate_hz"},
    {"motor_time_constant_s", &SimOptions::motor_time_constant_s, 0, 1,
     "s; first-order rotor speed lag, 0 = instant (hummingbird_params.yaml, F250: 0.05)"},
    {"min_rotor_speed_rpm", &SimOptions::min_rotor_speed_rpm, 0, 1e6,
     "rev/min; lowest rotor speed (F250 min_rpm 1500)"},
    {"max_rotor_speed_rpm", &SimOptions::max_rotor_speed_rpm, 100, 1e6,
     "rev/min; speed giving max_thrust / 4, thrust saturates there (F250 max_rpm 17096)"},
    {"drag_coefficient", &SimOptions::drag_coefficient, 0, 100,
     "kg/s; linear drag on the body-horizontal velocity (kr_mav_control: 0)"},
    {"odometry_delay_s", &SimOptions::odometry_delay_s, 0, 1,
     "s; the position loop reads the state this long ago against the reference of now, rounded "
     "to physics steps (the paper's ROS latency is unpublished; 5 ms is calibrated to its "
     "tracking errors, 0 = none)"},
    {"position_noise_m", &SimOptions::position_noise_m, 0, 10,
     "m; std of seeded white noise on the odometry position (not in the paper: 0)"},
    {"velocity_noise_mps", &SimOptions::velocity_noise_mps, 0, 10,
     "m/s; std of seeded white noise on the odometry velocity (not in the paper: 0)"},
    {"gust_force_n", &SimOptions::gust_force_n, 0, 1000,
     "N; std per axis of a seeded Ornstein-Uhlenbeck gust force (not in the paper: 0)"},
    {"gust_time_constant_s", &SimOptions::gust_time_constant_s, 0.001, 3600,
     "s; correlation time of the gusts"},
    {"settle_s", &SimOptions::settle_s, 0, 3600,
     "s; extra time holding the final position, counted in the metrics"},
    {"divergence_error_m", &SimOptions::divergence_error_m, 1e-6, 1e6,
     "m; tracking error at which the flight stops as diverged"},
};

// Choices, in enum order.
const char* const kAirframes[] = {"f250", "planner_model"};
const char* const kAirframeHelp =
    "f250: the paper's airframe (J = diag(6.7, 7.0, 6.3) g m^2, arm 0.125 m); planner_model: the "
    "inertia and arm ALTRO plans with";
const char* const kControllers[] = {"kr_so3", "lee"};
const char* const kControllerHelp =
    "kr_so3: kr_mav_control's SO3Control and attitude loop with gains.yaml (scaled from the F250 "
    "to another airframe's inertia); lee: the exact Lee et al. controller (the earlier simulator)";
const char* const kYawModes[] = {"along_path", "zero"};
const char* const kYawHelp =
    "along_path: PolyTracker's heading to the point 1.5 s ahead (pi/2 rad/s, pi rad/s^2); zero: "
    "constant yaw";
const char* const kInitialYawHelp =
    "1: start each flight at a seeded uniformly random heading, as the paper's evaluation did; "
    "0: start at yaw 0";
const char* const kJerkHelp =
    "1: feed the reference's jerk forward into the desired body rate; 0: PolyTracker sends none";

std::string format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

ParamSpecs sim_param_specs() {
  const SimOptions defaults;
  ParamSpecs specs;
  for (const NumberRow& row : kRows)
    specs.push_back({row.name, defaults.*row.field, row.min, row.max, row.help, false, {}});
  specs.push_back(
      {"jerk_feedforward", defaults.jerk_feedforward ? 1.0 : 0.0, 0, 1, kJerkHelp, true, {}});
  specs.push_back({"random_initial_yaw",
                   defaults.random_initial_yaw ? 1.0 : 0.0,
                   0,
                   1,
                   kInitialYawHelp,
                   true,
                   {}});
  specs.push_back({"yaw", static_cast<double>(defaults.yaw), 0, 1, kYawHelp, false,
                   std::vector<std::string>(std::begin(kYawModes), std::end(kYawModes))});
  specs.push_back({"airframe", static_cast<double>(defaults.airframe), 0, 1, kAirframeHelp, false,
                   std::vector<std::string>(std::begin(kAirframes), std::end(kAirframes))});
  specs.push_back({"controller", static_cast<double>(defaults.controller), 0, 1, kControllerHelp,
                   false,
                   std::vector<std::string>(std::begin(kControllers), std::end(kControllers))});
  return specs;
}

std::optional<std::string> sim_option_out_of_range(const SimOptions& options) {
  for (const NumberRow& row : kRows) {
    const double v = options.*row.field;
    if (!std::isfinite(v) || v < row.min || v > row.max)
      return std::string(row.name) + " must be in [" + format(row.min) + ", " + format(row.max) +
             "], got " + format(v);
  }
  return std::nullopt;
}

Result<SimOptions> parse_sim_options(const json& j) {
  auto values = resolve_params(sim_param_specs(), j, "simulation");
  if (!values) return values.error();
  SimOptions options;
  for (const NumberRow& row : kRows) options.*row.field = values->get(row.name);
  options.jerk_feedforward = values->get_int("jerk_feedforward") != 0;
  options.random_initial_yaw = values->get_int("random_initial_yaw") != 0;
  options.yaw = static_cast<YawMode>(values->get_int("yaw"));
  options.airframe = static_cast<Airframe>(values->get_int("airframe"));
  options.controller = static_cast<ControllerStyle>(values->get_int("controller"));
  if (auto e = options.invalid()) return invalid_argument("simulation: " + *e);
  return options;
}

json sim_options_to_json(const SimOptions& options) {
  json j = json::object();
  for (const NumberRow& row : kRows) j[row.name] = options.*row.field;
  j["jerk_feedforward"] = options.jerk_feedforward ? 1 : 0;
  j["random_initial_yaw"] = options.random_initial_yaw ? 1 : 0;
  j["yaw"] = kYawModes[static_cast<int>(options.yaw)];
  j["airframe"] = kAirframes[static_cast<int>(options.airframe)];
  j["controller"] = kControllers[static_cast<int>(options.controller)];
  return j;
}

}  // namespace mpb

#include "mpbench/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mpbench/sim/disturbances.hpp"
#include "mpbench/sim/rotors.hpp"
#include "mpbench/sim/sim_settings.hpp"

namespace mpb {
namespace {

bool finite(const QuadrotorState& x) {
  return x.p.allFinite() && x.v.allFinite() && x.w.allFinite() && x.q.coeffs().allFinite();
}

// Physics steps per position-loop update.
long control_period(const SimOptions& o) {
  return std::max(1L, std::lround(o.physics_rate_hz / o.control_rate_hz));
}

}  // namespace

QuadrotorParams airframe_params(Airframe airframe, QuadrotorParams params) {
  if (airframe == Airframe::f250) {
    params.inertia = Eigen::Vector3d(6.7e-3, 7.0e-3, 6.3e-3);
    params.arm_length = 0.125;
    params.torque_coefficient = 0.07 * 2 * 0.0762;
  }
  return params;
}

SimOptions SimOptions::ideal() {
  SimOptions o;
  o.physics_rate_hz = 500;
  o.control_rate_hz = 500;
  o.motor_time_constant_s = 0;
  o.odometry_delay_s = 0;
  o.min_rotor_speed_rpm = 0;
  o.max_rotor_speed_rpm = 2500 / kRpm;
  o.controller = ControllerStyle::lee;
  o.jerk_feedforward = true;
  o.yaw = YawMode::zero;
  o.random_initial_yaw = false;
  o.airframe = Airframe::planner_model;
  o.sample_stride = 1;
  return o;
}

Se3Gains SimOptions::resolved_gains(const QuadrotorParams& params) const {
  Se3Gains g =
      gains ? *gains
            : (controller == ControllerStyle::lee ? Se3Gains::lee_tuned()
                                                  : Se3Gains::kr_mav_control(params.inertia));
  g.style = controller;
  return g;
}

std::optional<std::string> SimOptions::invalid() const {
  if (auto e = sim_option_out_of_range(*this)) return e;
  if (control_rate_hz > physics_rate_hz) {
    std::ostringstream os;
    os << "control_rate_hz (" << control_rate_hz << ") must not exceed physics_rate_hz ("
       << physics_rate_hz << ")";
    return os.str();
  }
  const double ratio = physics_rate_hz / control_rate_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    std::ostringstream os;
    os << "control_rate_hz must divide physics_rate_hz (" << physics_rate_hz << " / "
       << control_rate_hz << " = " << ratio << ")";
    return os.str();
  }
  if (min_rotor_speed_rpm >= max_rotor_speed_rpm) {
    std::ostringstream os;
    os << "min_rotor_speed_rpm (" << min_rotor_speed_rpm << ") must be below max_rotor_speed_rpm ("
       << max_rotor_speed_rpm << ")";
    return os.str();
  }
  if (!(sample_stride >= 0))
    return "sample_stride must be >= 0, got " + std::to_string(sample_stride);
  return std::nullopt;
}

SimResult simulate(const Trajectory& reference, const QuadrotorParams& given,
                   const SimOptions& options) {
  SimResult result;
  const QuadrotorParams params = airframe_params(options.airframe, given);
  if (auto e = options.invalid()) {
    result.diverged = true;
    result.reason = "invalid options: " + *e;
    return result;
  }
  if (reference.empty()) {
    result.diverged = true;
    result.reason = "empty reference trajectory";
    return result;
  }

  const double total = reference.duration() + options.settle_s;
  const long steps =
      std::max(1L, static_cast<long>(std::ceil(total * options.physics_rate_hz - 1e-9)));
  const double dt = total / static_cast<double>(steps);
  const long period = control_period(options);
  const Se3Controller controller(params, options.resolved_gains(params));
  const double k = options.thrust_coefficient(params);
  const double w_min = options.min_rotor_speed(), w_max = options.max_rotor_speed();
  const long stride = options.sample_stride;
  result.samples.reserve(static_cast<size_t>(stride > 0 ? steps / stride + 2 : 2));

  // Initial state: on the reference, at the attitude and rate the controller asks for there.
  ReferenceFeedOptions feed_options;
  feed_options.jerk_feedforward = options.jerk_feedforward;
  feed_options.yaw = options.yaw;
  if (options.random_initial_yaw)
    feed_options.initial_yaw = Rng(derive_seed(options.seed, 3)).uniform(-M_PI, M_PI);
  ReferenceFeed feed(reference, feed_options);
  Se3Reference ref = feed.at(0, 0);
  QuadrotorState x;
  x.p = ref.p;
  x.v = ref.v;
  // The desired body rate depends on the attitude (through the acceleration the thrust gives
  // there), so iterate: from level, three rounds settle it to rounding on any flyable start.
  for (int round = 0; round < 4; ++round) {
    const Se3Command c0 = controller.compute(x, ref);
    x.q = Eigen::Quaterniond(c0.desired.R).normalized();
    x.w = c0.desired.omega;
  }

  // Rotor speed commands: the inverse mixer's thrusts as speeds, clipped to the vehicle's range
  // (quadrotor_simulator_so3 clips w^2 at 0, Quadrotor::setInput clips to [min_rpm, max_rpm]).
  bool clipped = false;
  auto speed_command = [&](const Se3Command& c) {
    const Eigen::Vector4d f = rotor_thrusts(params, c.wrench());
    const Eigen::Vector4d raw = (f.cwiseMax(0.0) / k).cwiseSqrt();
    const Eigen::Vector4d w = raw.cwiseMax(w_min).cwiseMin(w_max);
    clipped = (w.array() != raw.array()).any() || (f.array() < 0).any();
    return w;
  };

  OdometryNoise odometry(options.position_noise_m, options.velocity_noise_mps,
                         derive_seed(options.seed, 1));
  GustForce gust(options.gust_force_n, options.gust_time_constant_s, dt,
                 derive_seed(options.seed, 2));
  ExternalLoads loads;
  loads.drag_coefficient = options.drag_coefficient;
  RotorLag rotors(options.motor_time_constant_s, dt);
  // The last `delay` states, oldest next to be overwritten: step s writes slot s % size, so the
  // state of step s - delay sits in slot (s + 1) % size (the initial state before the start).
  const long delay = std::lround(options.odometry_delay_s / dt);
  std::vector<QuadrotorState> history(delay > 0 ? static_cast<size_t>(delay + 1) : 0, x);
  auto delayed = [&](long step) -> const QuadrotorState& {
    if (delay == 0) return x;
    history[static_cast<size_t>(step % (delay + 1))] = x;
    return history[static_cast<size_t>((step + 1) % (delay + 1))];
  };
  AttitudeCommand held = controller.position_loop(odometry.measure(x), ref);
  rotors.reset(speed_command(controller.attitude_loop(x, held)));

  double error_sum = 0;
  long saturated_steps = 0, states = 0;
  Eigen::Vector3d p_ref = ref.p;
  auto record = [&](double t, const Eigen::Vector4d& speeds) {
    result.samples.push_back({t, x.p, x.v, p_ref, x.q, speeds});
  };
  // Tracking error of the current state; false once the flight has diverged.
  auto measure = [&](double t) {
    const double e = (x.p - p_ref).norm();
    if (!finite(x) || !std::isfinite(e)) {
      result.diverged = true;
      result.reason = "state not finite at t = " + std::to_string(t);
      return false;
    }
    error_sum += e;
    ++states;
    result.max_tracking_error_m = std::max(result.max_tracking_error_m, e);
    if (e > options.divergence_error_m) {
      result.diverged = true;
      result.reason = "tracking error " + std::to_string(e) + " m at t = " + std::to_string(t);
      return false;
    }
    return true;
  };

  long step = 0;
  bool ok = measure(0);
  for (; ok && step < steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    const QuadrotorState& sensed = delayed(step);
    if (step % period == 0) {
      if (step > 0) ref = feed.at(t, static_cast<double>(period) * dt);
      held = controller.position_loop(odometry.measure(sensed), ref);
    }
    const Eigen::Vector4d command = speed_command(controller.attitude_loop(x, held));
    saturated_steps += clipped;
    const RotorStep w = rotors.advance(command);
    if (stride > 0 ? step % stride == 0 : step == 0) record(t, w.start);
    result.rotor_speed_cubed_integral += w.speed_cubed_integral.sum();
    loads.force = gust.force();
    const StepThrusts thrusts{k * w.start.cwiseAbs2(), k * w.middle.cwiseAbs2(),
                              k * w.end.cwiseAbs2()};
    x = rk4_step(params, x, thrusts, loads, dt);
    gust.advance();

    const double t_next = static_cast<double>(step + 1) * dt;
    p_ref = reference.position(t_next);
    ok = measure(t_next);
  }

  result.flown_s = static_cast<double>(step) * dt;
  if (step > 0) {
    record(result.flown_s, rotors.speeds());
    result.mean_rotor_speed_cubed = result.rotor_speed_cubed_integral / result.flown_s;
    result.saturated_fraction = static_cast<double>(saturated_steps) / static_cast<double>(step);
  }
  if (states > 0) result.mean_tracking_error_m = error_sum / static_cast<double>(states);
  return result;
}

}  // namespace mpb

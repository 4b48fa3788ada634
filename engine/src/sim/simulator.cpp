#include "mpbench/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mpb {
namespace {

std::optional<std::string> out_of_range(const char* name, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return std::nullopt;
  std::ostringstream os;
  os << name << " must be in [" << lo << ", " << hi << "], got " << v;
  return os.str();
}

bool finite(const QuadrotorState& x) {
  return x.p.allFinite() && x.v.allFinite() && x.w.allFinite() && x.q.coeffs().allFinite();
}

}  // namespace

std::optional<std::string> SimOptions::invalid() const {
  if (auto e = out_of_range("rate_hz", rate_hz, 500, 100000)) return e;
  if (auto e = out_of_range("settle_s", settle_s, 0, 3600)) return e;
  if (auto e = out_of_range("sample_stride", sample_stride, 0, 1e9)) return e;
  if (auto e = out_of_range("divergence_error_m", divergence_error_m, 1e-6, 1e6)) return e;
  if (auto e = out_of_range("motor_time_constant_s", motor_time_constant_s, 0, 1)) return e;
  return std::nullopt;
}

Se3Reference reference_at(const Trajectory& reference, double t) {
  Se3Reference ref;
  if (reference.empty()) return ref;
  ref.p = reference.position(t);
  if (t > reference.duration()) return ref;  // holding the end point
  ref.v = reference.velocity(t);
  ref.a = reference.acceleration(t);
  ref.j = reference.jerk(t);
  return ref;
}

SimResult simulate(const Trajectory& reference, const QuadrotorParams& params,
                   const SimOptions& options) {
  SimResult result;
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
  const long steps = std::max(1L, static_cast<long>(std::ceil(total * options.rate_hz - 1e-9)));
  const double dt = total / static_cast<double>(steps);
  const Se3Controller controller(params, options.gains);
  const double k = params.k_thrust();
  const double f_min = k * params.min_rotor_speed * params.min_rotor_speed;
  const double f_max = params.rotor_max_thrust();
  const long stride = options.sample_stride;
  result.samples.reserve(static_cast<size_t>(stride > 0 ? steps / stride + 2 : 2));

  // Initial state: on the reference, at the attitude and rate the controller asks for there.
  Se3Reference ref = reference_at(reference, 0);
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

  // Motor lag state: the rotors start at the speeds of the first command (steady state).
  const bool lagged = options.motor_time_constant_s > 0;
  const double decay = lagged ? std::exp(-dt / options.motor_time_constant_s) : 0;
  const double decay_half = lagged ? std::exp(-0.5 * dt / options.motor_time_constant_s) : 0;
  auto clamp = [&](const Eigen::Vector4d& f) { return f.cwiseMax(f_min).cwiseMin(f_max).eval(); };
  Eigen::Vector4d rotor =
      (clamp(rotor_thrusts(params, controller.compute(x, ref).wrench())) / k).cwiseSqrt();

  double error_sum = 0, cubed_sum = 0;
  long saturated_steps = 0, states = 0;
  Eigen::Vector4d omega = Eigen::Vector4d::Zero();
  auto record = [&](double t) { result.samples.push_back({t, x.p, x.v, ref.p, x.q, omega}); };
  // Tracking error of the current state against ref; false once the flight has diverged.
  auto measure = [&](double t) {
    const double e = (x.p - ref.p).norm();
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
    const Se3Command cmd = controller.compute(x, ref);
    Eigen::Vector4d f = rotor_thrusts(params, cmd.wrench());
    const Eigen::Vector4d clamped = clamp(f);
    if (clamped != f) ++saturated_steps;
    const Eigen::Vector4d omega_cmd = (clamped / k).cwiseSqrt();
    if (lagged) {
      // Exact first-order response over the step; the thrust uses the midpoint speed.
      omega = omega_cmd + (rotor - omega_cmd) * decay_half;
      rotor = omega_cmd + (rotor - omega_cmd) * decay;
      f = k * omega.cwiseAbs2();
    } else {
      f = clamped;
      omega = omega_cmd;
    }
    cubed_sum += omega.array().cube().sum();
    if (stride > 0 ? step % stride == 0 : step == 0) record(t);

    x = rk4_step(params, x, f, dt);
    const double t_next = static_cast<double>(step + 1) * dt;
    ref = reference_at(reference, t_next);
    ok = measure(t_next);
  }

  result.flown_s = static_cast<double>(step) * dt;
  if (step > 0) {
    record(result.flown_s);
    result.mean_rotor_speed_cubed = cubed_sum / static_cast<double>(step);
    result.saturated_fraction = static_cast<double>(saturated_steps) / static_cast<double>(step);
  }
  if (states > 0) result.mean_tracking_error_m = error_sum / static_cast<double>(states);
  return result;
}

}  // namespace mpb

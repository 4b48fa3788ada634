#include "mpbench/sim/rotors.hpp"

#include <cmath>

namespace mpb {

RotorLag::RotorLag(double time_constant_s, double dt) : dt_(dt), lagged_(time_constant_s > 0) {
  if (!lagged_) return;
  const double tau = time_constant_s;
  decay_half_ = std::exp(-0.5 * dt / tau);
  decay_ = std::exp(-dt / tau);
  // (1 - exp(-n dt / tau)) tau / n, with expm1 for accuracy when dt << tau.
  e1_ = -std::expm1(-dt / tau) * tau;
  e2_ = -std::expm1(-2 * dt / tau) * tau / 2;
  e3_ = -std::expm1(-3 * dt / tau) * tau / 3;
}

RotorStep RotorLag::advance(const Eigen::Vector4d& command) {
  RotorStep step;
  if (!lagged_) {
    speeds_ = command;
    step.start = step.middle = step.end = command;
    step.speed_cubed_integral = command.array().cube() * dt_;
    return step;
  }
  const Eigen::Array4d c = command.array();
  const Eigen::Array4d d = speeds_.array() - c;  // w(s) = c + d exp(-s / tau)
  step.start = speeds_;
  step.middle = (c + d * decay_half_).matrix();
  step.end = (c + d * decay_).matrix();
  // (c + d E)^3 = c^3 + 3 c^2 d E + 3 c d^2 E^2 + d^3 E^3, term by term.
  step.speed_cubed_integral =
      (c.cube() * dt_ + 3 * c.square() * d * e1_ + 3 * c * d.square() * e2_ + d.cube() * e3_)
          .matrix();
  speeds_ = step.end;
  return step;
}

}  // namespace mpb

#include "mpbench/sim/disturbances.hpp"

#include <cmath>

namespace mpb {

double NormalSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: u1 in (0, 1] so that the logarithm is finite.
  const double u1 = 1.0 - rng_.uniform(), u2 = rng_.uniform();
  const double r = std::sqrt(-2.0 * std::log(u1)), angle = 2.0 * M_PI * u2;
  spare_ = r * std::sin(angle);
  has_spare_ = true;
  return r * std::cos(angle);
}

QuadrotorState OdometryNoise::measure(const QuadrotorState& truth) {
  QuadrotorState seen = truth;
  if (sigma_p_ > 0) seen.p += sigma_p_ * normal_.next3();
  if (sigma_v_ > 0) seen.v += sigma_v_ * normal_.next3();
  return seen;
}

GustForce::GustForce(double sigma_n, double time_constant_s, double dt, uint64_t seed)
    : sigma_(sigma_n), normal_(seed) {
  if (!(sigma_ > 0)) return;
  a_ = std::exp(-dt / time_constant_s);
  b_ = sigma_ * std::sqrt(-std::expm1(-2 * dt / time_constant_s));  // sigma sqrt(1 - a^2)
  force_ = sigma_ * normal_.next3();
}

void GustForce::advance() {
  if (!(sigma_ > 0)) return;
  force_ = a_ * force_ + b_ * normal_.next3();
}

}  // namespace mpb

#pragma once
// Seeded disturbances beyond the paper's simulator, for robustness studies (off by default):
// noise on the odometry the position loop sees, and wind gusts as an external force. Both are
// deterministic for a seed on every platform (core/rng.hpp; the normal draws are Box-Muller on
// its uniform draws, not std::normal_distribution, whose algorithm is implementation-defined).
#include <cstdint>

#include <Eigen/Core>

#include "mpbench/core/rng.hpp"
#include "mpbench/dynamics/quadrotor.hpp"

namespace mpb {

// Standard normal draws, two per pair of uniforms.
class NormalSource {
 public:
  explicit NormalSource(uint64_t seed) : rng_(seed) {}
  double next();
  Eigen::Vector3d next3() { return {next(), next(), next()}; }

 private:
  Rng rng_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// White Gaussian noise on position and velocity, drawn anew for each odometry message (the
// attitude loop reads the true attitude and rate, as quadrotor_simulator_so3 does).
class OdometryNoise {
 public:
  OdometryNoise(double position_sigma_m, double velocity_sigma_mps, uint64_t seed)
      : sigma_p_(position_sigma_m), sigma_v_(velocity_sigma_mps), normal_(seed) {}
  QuadrotorState measure(const QuadrotorState& truth);

 private:
  double sigma_p_, sigma_v_;
  NormalSource normal_;
};

// A gust force per world axis as a stationary Ornstein-Uhlenbeck process with standard
// deviation sigma (N) and correlation time tau (s), sampled exactly every dt:
// f_(k+1) = a f_k + sigma sqrt(1 - a^2) n_k, a = exp(-dt / tau), f_0 ~ N(0, sigma^2).
class GustForce {
 public:
  GustForce(double sigma_n, double time_constant_s, double dt, uint64_t seed);
  const Eigen::Vector3d& force() const { return force_; }  // N, held over the current step
  void advance();

 private:
  double sigma_, a_ = 0, b_ = 0;
  NormalSource normal_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
};

}  // namespace mpb

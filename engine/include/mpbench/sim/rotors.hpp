#pragma once
// The four rotors' speeds under a first-order lag toward their commanded speeds, as in
// kr_mav_control's Quadrotor.cpp (motor_rpm' = (input - motor_rpm) / motor_time_constant),
// integrated exactly: over a step of length h toward a held command c, the speed is
// w(s) = c + (w0 - c) exp(-s / tau). The rotor power is proportional to w^3 (a propeller's drag
// torque grows with w^2), so the step also returns the exact integral of w^3.
#include <Eigen/Core>

namespace mpb {

struct RotorStep {
  Eigen::Vector4d start, middle, end;    // rad/s at 0, h/2 and h
  Eigen::Vector4d speed_cubed_integral;  // int_0^h w_i^3 ds, (rad/s)^3 s
};

class RotorLag {
 public:
  // time_constant_s = 0 is an ideal rotor: it takes its command at the start of the step.
  RotorLag(double time_constant_s, double dt);

  void reset(const Eigen::Vector4d& speeds) { speeds_ = speeds; }
  const Eigen::Vector4d& speeds() const { return speeds_; }

  // One step of length dt toward `command` (rad/s, held over the step).
  RotorStep advance(const Eigen::Vector4d& command);

 private:
  double dt_;
  bool lagged_;
  double decay_half_ = 0, decay_ = 0;  // exp(-dt / 2 tau), exp(-dt / tau)
  // int_0^dt exp(-n s / tau) ds for n = 1, 2, 3.
  double e1_ = 0, e2_ = 0, e3_ = 0;
  Eigen::Vector4d speeds_ = Eigen::Vector4d::Zero();
};

}  // namespace mpb

#pragma once
// Differential flatness of the quadrotor (Mellinger and Kumar 2011; Wang et al. 2022, section
// V-A without drag): along a flat output p(t) the collective thrust is f = m ||a + g e3||,
// independent of yaw. Forward gives f, backward the chain rule df/da.
#include <Eigen/Core>

namespace mpb {

class FlatThrust {
 public:
  FlatThrust(double mass, double gravity) : mass_(mass), gravity_(gravity) {}
  double thrust(const Eigen::Vector3d& a) const { return mass_ * lifted(a).norm(); }
  // df/da = m (a + g e3) / ||a + g e3||; zero at free fall, where f is not differentiable.
  Eigen::Vector3d thrust_gradient(const Eigen::Vector3d& a) const;

 private:
  Eigen::Vector3d lifted(const Eigen::Vector3d& a) const {
    return a + Eigen::Vector3d(0, 0, gravity_);
  }
  double mass_, gravity_;
};

}  // namespace mpb

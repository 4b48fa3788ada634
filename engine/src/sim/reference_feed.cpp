#include "mpbench/sim/reference_feed.hpp"

#include <algorithm>
#include <cmath>

namespace mpb {
namespace {

double wrap(double angle) {
  return std::remainder(angle, 2 * M_PI);
}  // into [-pi, pi]

}  // namespace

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

Se3Reference ReferenceFeed::at(double t, double dt) {
  Se3Reference ref = reference_at(reference_, t);
  if (!options_.jerk_feedforward) ref.j.setZero();
  if (options_.yaw == YawMode::along_path && dt > 0 && t <= reference_.duration()) {
    // Head for the point look_ahead_s ahead (or the end), accelerating the yaw towards it at
    // most max_yaw_accel up to max_yaw_rate; slowing down is not limited.
    const double T = reference_.duration();
    const Eigen::Vector3d ahead = reference_.position(std::min(t + options_.look_ahead_s, T));
    const Eigen::Vector3d dir = ahead - ref.p;
    const double target = dir.norm() > 0.1 ? std::atan2(dir.y(), dir.x()) : yaw_;
    double step = wrap(target - yaw_);
    const double sign = step >= 0 ? 1.0 : -1.0;
    const double end_rate = std::clamp(yaw_rate_ + sign * options_.max_yaw_accel * dt,
                                       -options_.max_yaw_rate, options_.max_yaw_rate);
    const double max_step = 0.5 * (yaw_rate_ + end_rate) * dt;
    if (std::abs(step) > std::abs(max_step)) step = max_step;
    yaw_rate_ = step / dt;
    yaw_ = wrap(yaw_ + step);
  } else if (dt > 0) {
    yaw_rate_ = 0;  // after the end the tracker holds the last yaw
  }
  ref.yaw = yaw_;
  ref.yaw_rate = yaw_rate_;
  return ref;
}

}  // namespace mpb

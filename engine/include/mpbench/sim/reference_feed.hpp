#pragma once
// What the trajectory tracker hands the position loop at each update. In the paper's stack that
// is kr_trackers' PolyTracker: it evaluates the trajectory's position, velocity and
// acceleration at the current time, leaves the jerk at zero (so the controller gets no body-
// rate feed-forward from the reference), and turns the heading towards the point 1.5 s ahead,
// with the yaw rate limited to pi/2 rad/s and the yaw acceleration to pi rad/s^2. After the end
// it holds the final position with zero derivatives and the last yaw.
#include "mpbench/sim/se3_controller.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

enum class YawMode {
  along_path,  // PolyTracker's heading: towards the trajectory 1.5 s ahead, rate-limited
  zero,        // constant 0 (yaw enters no metric; the earlier simulator's choice)
};

struct ReferenceFeedOptions {
  bool jerk_feedforward = false;  // PolyTracker sends no jerk
  YawMode yaw = YawMode::along_path;
  double look_ahead_s = 1.5;       // PolyTracker time_forward_
  double max_yaw_rate = M_PI / 2;  // rad/s, max_dyaw_
  double max_yaw_accel = M_PI;     // rad/s^2, max_ddyaw_
  double initial_yaw = 0;          // rad, the vehicle's heading at the start
};

class ReferenceFeed {
 public:
  ReferenceFeed(const Trajectory& reference, const ReferenceFeedOptions& options)
      : reference_(reference), options_(options), yaw_(options.initial_yaw) {}

  // The reference at time t; `dt` is the time since the previous call (the yaw limiter's step;
  // 0 on the first call). Calls must come in time order.
  Se3Reference at(double t, double dt);

 private:
  const Trajectory& reference_;
  ReferenceFeedOptions options_;
  double yaw_, yaw_rate_ = 0;
};

// The full flat-output reference at t (p, v, a, j, yaw 0); after the end, the final position.
Se3Reference reference_at(const Trajectory& reference, double t);

}  // namespace mpb

#include "mpbench/backend/altro_reference.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mpbench/backend/altro_retiming.hpp"
#include "mpbench/backend/minco.hpp"

namespace mpb {
namespace {

bool finite(const Eigen::Vector3d& p) {
  return p.allFinite();
}

std::vector<double> cumulative_lengths(const std::vector<Eigen::Vector3d>& path) {
  std::vector<double> cum(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) cum[i] = cum[i - 1] + (path[i] - path[i - 1]).norm();
  return cum;
}

// The minimum-jerk spline (MINCO, s = 3), rest to rest, through points `spacing` apart in arc
// length along the path, each reached when the timing `time_at(arc length)` says: a smooth
// reference on the same clock as the trapezoid rule, without the polyline's corners. Through the
// waypoints themselves it would not do: grid paths turn in 0.1 m zigzags, and an interpolating
// spline through them swings metres wide.
template <class TimeAt>
Trajectory smoothed_path(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& cum,
                         double spacing, TimeAt time_at) {
  const double L = cum.back();
  const int pieces = std::max(1, static_cast<int>(std::ceil(L / spacing - 1e-9)));
  Eigen::Matrix3d head = Eigen::Matrix3d::Zero(), tail = Eigen::Matrix3d::Zero();
  head.col(0) = path.front();
  tail.col(0) = path.back();
  Eigen::Matrix3Xd q(3, pieces - 1);
  Eigen::VectorXd T(pieces);
  double previous = 0;
  for (int i = 1; i <= pieces; ++i) {
    const double s = L * i / pieces;
    const double t = time_at(s);
    T[i - 1] = std::max(t - previous, 1e-3);
    previous = t;
    if (i < pieces) q.col(i - 1) = point_at_arc_length(path, cum, s);
  }
  MinJerkSpline spline;
  spline.reset(head, tail, pieces);
  spline.update(q, T);
  return spline.trajectory();
}

// Corridor polytope for each knot: the knot's share of the reference arc length, mapped onto the
// corridor path, picks a segment (= polytope); a neighbour that contains the reference point
// wins over one that does not; indices never decrease along the horizon.
std::vector<int> assign_polytopes(const std::vector<Eigen::Vector3d>& ref, const Corridor& c) {
  const int M = static_cast<int>(c.polytopes.size());
  const int K = static_cast<int>(ref.size());
  std::vector<int> out(ref.size(), 0);
  const std::vector<double> ref_cum = cumulative_lengths(ref);
  const bool has_path = static_cast<int>(c.path.size()) == M + 1;
  const std::vector<double> cor_cum = has_path ? cumulative_lengths(c.path) : std::vector<double>{};
  int prev = 0;
  for (int k = 0; k < K; ++k) {
    const double frac = ref_cum.back() > 0 ? ref_cum[k] / ref_cum.back() : 0.0;
    int j;
    if (has_path && cor_cum.back() > 0) {
      const double s = frac * cor_cum.back();
      j = static_cast<int>(std::upper_bound(cor_cum.begin(), cor_cum.end(), s) - cor_cum.begin()) -
          1;
    } else {
      j = static_cast<int>(frac * M);
    }
    j = std::clamp(j, prev, M - 1);
    if (!c.polytopes[j].contains(ref[k], 1e-6)) {
      for (int cand : {j + 1, j - 1, j + 2}) {
        if (cand >= prev && cand < M && c.polytopes[cand].contains(ref[k], 1e-6)) {
          j = cand;
          break;
        }
      }
    }
    out[k] = prev = j;
  }
  return out;
}

}  // namespace

Result<AltroReference> build_altro_reference(const FrontEndResult& frontend,
                                             const Corridor& corridor, const RobotLimits& limits,
                                             const AltroHorizonOptions& options) {
  if (!(options.dt > 0)) return invalid_argument("altro: dt must be positive");
  if (auto e = limits.invalid()) return invalid_argument("altro: " + *e);
  if (corridor.polytopes.empty()) return invalid_argument("altro: empty corridor");
  for (size_t i = 0; i < corridor.polytopes.size(); ++i) {
    const Polytope& P = corridor.polytopes[i];
    if (P.faces() == 0 || P.A.rows() != P.b.size() || !P.A.allFinite() || !P.b.allFinite())
      return invalid_argument("altro: corridor polytope " + std::to_string(i) +
                              " has no faces or non-finite entries");
  }
  AltroReference ref;
  ref.dt = options.dt;
  const bool kinodynamic = !frontend.states.empty();
  if (kinodynamic) {
    const double T = frontend.duration_s;
    if (!std::isfinite(T) || T <= 0)
      return invalid_argument("altro: kinodynamic plan has duration " + std::to_string(T));
    for (const TimedState& s : frontend.states)
      if (!std::isfinite(s.t) || !finite(s.p) || !finite(s.v))
        return invalid_argument("altro: front-end states contain NaN or inf");
    for (size_t i = 1; i < frontend.states.size(); ++i)
      if (frontend.states[i].t < frontend.states[i - 1].t)
        return invalid_argument("altro: front-end states are not in time order");
    const PlanCurve plan(frontend.states);
    PlanRetiming::Options clock;
    clock.turn_window = options.turn_window;
    clock.pace = options.kinodynamic_pace * limits.v_max;
    clock.crawl_speed = options.crawl_fraction * limits.v_max;
    clock.paced_turn_window = options.paced_turn_window;
    const PlanRetiming retiming(plan, limits.v_max, limits.a_max, clock);
    const double horizon = retiming.duration();
    const double N = std::ceil(horizon / options.dt - 1e-9);
    if (N + 1 > options.max_knots)
      return invalid_argument("altro: horizon of " + std::to_string(static_cast<int>(N) + 1) +
                              " knots exceeds max_knots");
    Eigen::Vector3d p, v;
    for (int k = 0; k <= static_cast<int>(N); ++k) {
      double tau, speed;
      retiming.lookup(k * options.dt, tau, speed);
      plan.evaluate(tau, p, v);
      ref.p.push_back(p);
      // Along the plan's direction at the profile's speed (nothing where the plan rests).
      const double norm = v.norm();
      ref.v.push_back(norm > 1e-9 ? Eigen::Vector3d(v * (speed / norm)) : Eigen::Vector3d::Zero());
    }
    ref.p.back() = frontend.states.back().p;
    ref.v.back().setZero();
    ref.has_velocity = true;
    ref.goal = frontend.states.back().p;
  } else {
    const std::vector<Eigen::Vector3d>& path = frontend.path;
    if (path.empty()) return invalid_argument("altro: front-end path is empty");
    for (const auto& p : path)
      if (!finite(p)) return invalid_argument("altro: front-end path contains NaN or inf");
    const std::vector<double> cum = cumulative_lengths(path);
    const double L = cum.back();
    if (!(L > 1e-6)) return invalid_argument("altro: path has zero length (zero duration)");
    const PathTiming timing(path, options.cruise_fraction * limits.v_max, limits.a_max,
                            options.turn_window);
    const double T = timing.duration();
    const int N = static_cast<int>(std::ceil(T / options.dt - 1e-9));
    if (N + 1 > options.max_knots)
      return invalid_argument("altro: horizon of " + std::to_string(N + 1) +
                              " knots exceeds max_knots");
    const double stretch = T / (N * options.dt);  // profile time per horizon time
    if (options.smooth_geometric) {
      const Trajectory spline = smoothed_path(path, cum, options.smoothing_spacing, [&](double s) {
        return timing.time_at(s) / stretch;
      });
      for (int k = 0; k <= N; ++k) {
        ref.p.push_back(spline.position(k * options.dt));
        ref.v.push_back(spline.velocity(k * options.dt));
      }
      ref.has_velocity = true;
    } else {
      for (int k = 0; k <= N; ++k) {
        ref.p.push_back(
            point_at_arc_length(path, cum, timing.arc_length_at(k * options.dt * stretch)));
        ref.v.push_back(Eigen::Vector3d::Zero());
      }
    }
    ref.p.back() = path.back();
    ref.v.back().setZero();
    ref.goal = path.back();
  }
  if (ref.p.size() < 2) return invalid_argument("altro: horizon shorter than one step");
  ref.polytope = assign_polytopes(ref.p, corridor);
  return ref;
}

}  // namespace mpb

#pragma once
// The one trajectory type every back-end produces and the simulator flies: a piecewise
// polynomial in 3-D. Piece i has duration T_i and coefficients c_i (3 x (degree + 1), column k
// multiplies s^k with s the time since the piece began).
#include <vector>

#include <Eigen/Core>

namespace mpb {

struct TrajectorySample {
  double t = 0;
  Eigen::Vector3d p, v, a, j;
};

class Trajectory {
 public:
  using Coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>;

  void add_piece(double duration, const Coefficients& coefficients);
  // Quintic Hermite pieces through knots (t_k, p_k, v_k, a_k): continuous up to acceleration.
  // Used for back-ends whose solution is a sequence of states (ALTRO). Times must increase.
  static Trajectory from_knots(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
                               const std::vector<Eigen::Vector3d>& v,
                               const std::vector<Eigen::Vector3d>& a);

  bool empty() const { return durations_.empty(); }
  int pieces() const { return static_cast<int>(durations_.size()); }
  double duration() const { return total_; }
  double piece_duration(int i) const { return durations_[i]; }
  const Coefficients& piece_coefficients(int i) const { return coefficients_[i]; }

  // d^order p / dt^order at t, clamped to [0, duration()].
  Eigen::Vector3d derivative(double t, int order) const;
  Eigen::Vector3d position(double t) const { return derivative(t, 0); }
  Eigen::Vector3d velocity(double t) const { return derivative(t, 1); }
  Eigen::Vector3d acceleration(double t) const { return derivative(t, 2); }
  Eigen::Vector3d jerk(double t) const { return derivative(t, 3); }

  // Samples at t = 0, dt, 2 dt, ..., and always at duration().
  std::vector<TrajectorySample> sample(double dt) const;

 private:
  std::vector<double> durations_;
  std::vector<double> starts_;  // start time of each piece
  std::vector<Coefficients> coefficients_;
  double total_ = 0;
};

}  // namespace mpb

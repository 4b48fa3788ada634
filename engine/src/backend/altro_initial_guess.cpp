#include "mpbench/backend/altro_initial_guess.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace mpb {
namespace {

// Central difference of a per-knot series, zero at both ends (rest and hover there).
std::vector<Eigen::Vector3d> knot_derivative(const std::vector<Eigen::Vector3d>& y, double dt) {
  std::vector<Eigen::Vector3d> d(y.size(), Eigen::Vector3d::Zero());
  for (size_t k = 1; k + 1 < y.size(); ++k) d[k] = (y[k + 1] - y[k - 1]) / (2 * dt);
  return d;
}

// Tracking weights of the seed's LQR, per error-state block (dp, phi, dv, dw, df) and per thrust
// rate: position and attitude firmly, rates and thrusts loosely. Any positive choice stabilises;
// these follow the reference within centimetres on the test plans.
AltroError seed_state_weights() {
  AltroError q;
  q << Eigen::Vector3d::Constant(10), Eigen::Vector3d::Constant(10), Eigen::Vector3d::Constant(1),
      Eigen::Vector3d::Constant(0.1), Eigen::Vector4d::Constant(0.01);
  return q;
}
constexpr double kSeedRateWeight = 1e-2;  // s^2/N^2
constexpr double kSeedTerminalScale = 10;

}  // namespace

void flat_reference(const AltroReference& ref, const QuadrotorParams& params, double thrust_min,
                    double thrust_max, std::vector<AltroState>& X,
                    std::vector<Eigen::Vector4d>& U) {
  const int K = ref.knots();
  const std::vector<Eigen::Vector3d> a = knot_derivative(ref.v, ref.dt);
  const std::vector<Eigen::Vector3d> j = knot_derivative(a, ref.dt);
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  X.assign(K, AltroState{});
  std::vector<double> collective(K);
  for (int k = 0; k < K; ++k) {
    QuadrotorState& b = X[k].body;
    b.p = ref.p[k];
    b.v = ref.v[k];
    const Eigen::Vector3d lift = a[k] + params.gravity * e3;
    const double F = collective[k] = params.mass * lift.norm();
    const Eigen::Vector3d z = lift.normalized();
    const Eigen::Vector3d y_raw = z.cross(Eigen::Vector3d::UnitX());
    if (F > 1e-6 && y_raw.norm() > 1e-6) {  // else (free fall, body z along x): level, at rest
      const Eigen::Vector3d y = y_raw.normalized();
      const Eigen::Vector3d x = y.cross(z);
      Eigen::Matrix3d R;
      R << x, y, z;
      b.q = Eigen::Quaterniond(R);
      if (b.q.w() < 0) b.q.coeffs() *= -1;
      const Eigen::Vector3d h = params.mass / F * (j[k] - z.dot(j[k]) * z);
      b.w = Eigen::Vector3d(-h.dot(y), h.dot(x), 0);
    }
  }
  std::vector<Eigen::Vector3d> w(K);
  for (int k = 0; k < K; ++k) w[k] = X[k].body.w;
  const std::vector<Eigen::Vector3d> w_dot = knot_derivative(w, ref.dt);
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector3d& wk = w[k];
    const Eigen::Vector3d Jw = params.inertia.cwiseProduct(wk);
    const Eigen::Vector3d torque = params.inertia.cwiseProduct(w_dot[k]) + wk.cross(Jw);
    const Eigen::Vector4d wrench(collective[k], torque.x(), torque.y(), torque.z());
    X[k].thrust = rotor_thrusts(params, wrench).cwiseMax(thrust_min).cwiseMin(thrust_max);
  }
  U.assign(K - 1, Eigen::Vector4d::Zero());
  for (int k = 0; k + 1 < K; ++k) U[k] = (X[k + 1].thrust - X[k].thrust) / ref.dt;
}

void tracked_rollout(const AltroDynamics& dynamics, const std::vector<AltroState>& X_ref,
                     const std::vector<Eigen::Vector4d>& U_ref, double thrust_min,
                     double thrust_max, std::vector<AltroState>& X,
                     std::vector<Eigen::Vector4d>& U) {
  const int N = static_cast<int>(U_ref.size());
  const AltroError q = seed_state_weights();
  std::vector<Eigen::Matrix<double, kAltroInputDim, kAltroErrorDim>> gains(N);
  AltroStateMatrix P = (kSeedTerminalScale * q).asDiagonal();
  AltroStateMatrix A;
  AltroInputMatrix B;
  for (int k = N - 1; k >= 0; --k) {
    dynamics.jacobians(X_ref[k], U_ref[k], A, B);
    const AltroInputMatrix PB = P * B;
    const Eigen::Matrix4d S = kSeedRateWeight * Eigen::Matrix4d::Identity() + B.transpose() * PB;
    gains[k] = S.llt().solve(PB.transpose() * A);
    P = q.asDiagonal().toDenseMatrix() + A.transpose() * P * A - A.transpose() * PB * gains[k];
    P = 0.5 * (P + P.transpose()).eval();
  }
  X.resize(N + 1);
  U.resize(N);
  const double dt = dynamics.dt();
  for (int k = 0; k < N; ++k) {
    Eigen::Vector4d u = U_ref[k] - gains[k] * state_error(X[k], X_ref[k]);
    // Clip so the thrust at the interval's end stays within the rotor bounds.
    u = u.cwiseMax((Eigen::Vector4d::Constant(thrust_min) - X[k].thrust) / dt)
            .cwiseMin((Eigen::Vector4d::Constant(thrust_max) - X[k].thrust) / dt);
    U[k] = u;
    X[k + 1] = dynamics.step(X[k], u);
  }
}

}  // namespace mpb

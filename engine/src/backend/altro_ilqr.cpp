#include "mpbench/backend/altro_ilqr.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace mpb {

IlqrSolver::IlqrSolver(int knots)
    : knots_(knots),
      A_(knots - 1),
      B_(knots - 1),
      K_(knots - 1),
      d_(knots - 1),
      X_try_(knots),
      U_try_(knots - 1) {}

double IlqrSolver::objective(const AltroCost& cost, const AltroConstraints& constraints,
                             const std::vector<AltroState>& X,
                             const std::vector<Eigen::Vector4d>& U) {
  const int N = static_cast<int>(U.size());
  double J = 0;
  for (int k = 0; k < N; ++k) J += cost.stage(k, X[k], U[k]) + constraints.value(k, X[k]);
  return J + cost.terminal(X[N]) + constraints.value(N, X[N]);
}

bool IlqrSolver::backward_pass(const AltroCost& cost, const AltroConstraints& constraints,
                               const std::vector<AltroState>& X,
                               const std::vector<Eigen::Vector4d>& U) {
  const int N = knots_ - 1;
  ++work_.backward_passes;
  AltroError Vx, lx;
  AltroStateMatrix Vxx, lxx;
  Eigen::Vector4d lu;
  Eigen::Matrix4d luu;
  cost.terminal_expansion(X[N], Vx, Vxx);
  constraints.add_expansion(N, X[N], Vx, Vxx);
  expected_linear_ = expected_quadratic_ = 0;
  for (int k = N - 1; k >= 0; --k) {
    cost.stage_expansion(k, X[k], U[k], lx, lu, lxx, luu);
    constraints.add_expansion(k, X[k], lx, lxx);
    const AltroStateMatrix& A = A_[k];
    const AltroInputMatrix& B = B_[k];
    const AltroInputMatrix VB = Vxx * B;
    const AltroError Qx = lx + A.transpose() * Vx;
    const Eigen::Vector4d Qu = lu + B.transpose() * Vx;
    const AltroStateMatrix Qxx = lxx + A.transpose() * Vxx * A;
    const Eigen::Matrix4d Quu = luu + B.transpose() * VB;
    const Eigen::Matrix<double, 4, kAltroErrorDim> Qux = VB.transpose() * A;
    const Eigen::LLT<Eigen::Matrix4d> llt(Quu + rho_ * Eigen::Matrix4d::Identity());
    if (llt.info() != Eigen::Success) return false;
    K_[k] = -llt.solve(Qux);
    d_[k] = -llt.solve(Qu);
    const auto& K = K_[k];
    const Eigen::Vector4d& d = d_[k];
    Vx = Qx + K.transpose() * (Quu * d + Qu) + Qux.transpose() * d;
    const Eigen::Matrix<double, 4, kAltroErrorDim> QuuK = Quu * K;
    Vxx = Qxx + K.transpose() * QuuK + K.transpose() * Qux + Qux.transpose() * K;
    Vxx = 0.5 * (Vxx + Vxx.transpose()).eval();
    expected_linear_ += d.dot(Qu);
    expected_quadratic_ += 0.5 * d.dot(Quu * d);
  }
  return true;
}

IlqrStatus IlqrSolver::solve(const AltroDynamics& dynamics, const AltroCost& cost,
                             const AltroConstraints& constraints, std::vector<AltroState>& X,
                             std::vector<Eigen::Vector4d>& U, const IlqrOptions& opt, int budget,
                             int& iterations) {
  const int N = knots_ - 1;
  double J = objective(cost, constraints, X, U);
  for (int it = 0; it < opt.max_iterations; ++it) {
    if (budget <= 0) return IlqrStatus::max_iterations;
    for (int k = 0; k < N; ++k) dynamics.jacobians(X[k], U[k], A_[k], B_[k]);
    ++iterations;
    --budget;
    bool accepted = false;
    double J_new = J;
    while (!accepted) {
      if (!backward_pass(cost, constraints, X, U)) {
        rho_ = std::max(rho_ * opt.regularization_scale, opt.regularization_min);
        if (rho_ > opt.regularization_max) return IlqrStatus::stalled;
        continue;
      }
      // Small feed-forward steps everywhere: at a stationary point of this subproblem.
      double grad = 0;
      for (int k = 0; k < N; ++k)
        grad = std::max(grad, d_[k].cwiseAbs().maxCoeff() / (1.0 + U[k].cwiseAbs().maxCoeff()));
      if (grad < opt.gradient_tolerance) {
        rho_ = std::max(rho_ / opt.regularization_scale, 0.0);
        return IlqrStatus::converged;
      }
      double alpha = 1.0;
      for (int ls = 0; ls < opt.line_search_steps && !accepted; ++ls, alpha *= 0.5) {
        ++work_.rollouts;
        X_try_[0] = X[0];
        for (int k = 0; k < N; ++k) {
          U_try_[k] = U[k] + K_[k] * state_error(X_try_[k], X[k]) + alpha * d_[k];
          X_try_[k + 1] = dynamics.step(X_try_[k], U_try_[k]);
        }
        J_new = objective(cost, constraints, X_try_, U_try_);
        const double expected = -(alpha * expected_linear_ + alpha * alpha * expected_quadratic_);
        if (std::isfinite(J_new) && J_new < J &&
            (expected <= 0 || (J - J_new) / expected > opt.min_decrease_ratio))
          accepted = true;
      }
      if (!accepted) {
        rho_ = std::max(rho_ * opt.regularization_scale, opt.regularization_min);
        if (rho_ > opt.regularization_max) return IlqrStatus::stalled;
      }
    }
    X.swap(X_try_);
    U.swap(U_try_);
    const double decrease = J - J_new;
    J = J_new;
    rho_ = rho_ / opt.regularization_scale < opt.regularization_min
               ? 0.0
               : rho_ / opt.regularization_scale;
    if (decrease < opt.cost_tolerance) return IlqrStatus::converged;
  }
  return IlqrStatus::max_iterations;
}

}  // namespace mpb

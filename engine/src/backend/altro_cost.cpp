#include "mpbench/backend/altro_cost.hpp"

#include <cmath>

namespace mpb {

AltroCost::StateWeights AltroCost::stage_weights() const {
  return {w_.position, ref_->has_velocity ? w_.velocity : 0.0, w_.rate, w_.thrust};
}

AltroCost::StateWeights AltroCost::terminal_weights() const {
  return {w_.terminal_position, w_.terminal_velocity, w_.terminal_rate, w_.terminal_thrust};
}

double AltroCost::state_cost(const AltroState& x, const Eigen::Vector3d& p_ref,
                             const Eigen::Vector3d& v_ref, const StateWeights& w) const {
  const QuadrotorState& b = x.body;
  return 0.5 * w.position * (b.p - p_ref).squaredNorm() +
         0.5 * w.velocity * (b.v - v_ref).squaredNorm() + w_.attitude * (1.0 - std::abs(b.q.w())) +
         0.5 * w.rate * b.w.squaredNorm() +
         0.5 * w.thrust * (x.thrust.array() - hover_).matrix().squaredNorm();
}

double AltroCost::stage(int k, const AltroState& x, const Eigen::Vector4d& u) const {
  return state_cost(x, ref_->p[k], ref_->v[k], stage_weights()) +
         0.5 * w_.thrust_rate * u.squaredNorm();
}

double AltroCost::terminal(const AltroState& x) const {
  return state_cost(x, ref_->goal, Eigen::Vector3d::Zero(), terminal_weights());
}

void AltroCost::state_terms(const AltroState& x, const Eigen::Vector3d& p_ref,
                            const Eigen::Vector3d& v_ref, const StateWeights& w, AltroError& lx,
                            AltroStateMatrix& lxx) const {
  const QuadrotorState& b = x.body;
  lx.setZero();
  lxx.setZero();
  lx.segment<3>(0) = w.position * (b.p - p_ref);
  lxx.diagonal().segment<3>(0).setConstant(w.position);
  // d/dq (1 - |q_w|) = -sign(q_w) e_w; through G(q) = L(q) H its row 0 is -q_vec^T.
  const double sign = b.q.w() < 0 ? -1.0 : 1.0;
  lx.segment<3>(3) = w_.attitude * sign * b.q.vec();
  lxx.diagonal().segment<3>(3).setConstant(w_.attitude * std::abs(b.q.w()));
  lx.segment<3>(6) = w.velocity * (b.v - v_ref);
  lxx.diagonal().segment<3>(6).setConstant(w.velocity);
  lx.segment<3>(9) = w.rate * b.w;
  lxx.diagonal().segment<3>(9).setConstant(w.rate);
  lx.segment<4>(12) = w.thrust * (x.thrust.array() - hover_).matrix();
  lxx.diagonal().segment<4>(12).setConstant(w.thrust);
}

void AltroCost::stage_expansion(int k, const AltroState& x, const Eigen::Vector4d& u,
                                AltroError& lx, Eigen::Vector4d& lu, AltroStateMatrix& lxx,
                                Eigen::Matrix4d& luu) const {
  state_terms(x, ref_->p[k], ref_->v[k], stage_weights(), lx, lxx);
  lu = w_.thrust_rate * u;
  luu = w_.thrust_rate * Eigen::Matrix4d::Identity();
}

void AltroCost::terminal_expansion(const AltroState& x, AltroError& lx,
                                   AltroStateMatrix& lxx) const {
  state_terms(x, ref_->goal, Eigen::Vector3d::Zero(), terminal_weights(), lx, lxx);
}

}  // namespace mpb

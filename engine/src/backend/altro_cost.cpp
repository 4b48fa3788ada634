#include "mpbench/backend/altro_cost.hpp"

#include <cmath>

namespace mpb {
namespace {

double level_attitude_cost(const QuadrotorState& x) {
  return 1.0 - std::abs(x.q.w());
}

}  // namespace

double AltroCost::stage(int k, const QuadrotorState& x, const Eigen::Vector4d& u) const {
  const double wv = ref_->has_velocity ? w_.velocity : 0.0;
  return 0.5 * w_.position * (x.p - ref_->p[k]).squaredNorm() +
         0.5 * wv * (x.v - ref_->v[k]).squaredNorm() + w_.attitude * level_attitude_cost(x) +
         0.5 * w_.rate * x.w.squaredNorm() +
         0.5 * w_.thrust * (u.array() - hover_).matrix().squaredNorm();
}

double AltroCost::terminal(const QuadrotorState& x) const {
  return 0.5 * w_.terminal_position * (x.p - ref_->goal).squaredNorm() +
         0.5 * w_.terminal_velocity * x.v.squaredNorm() + w_.attitude * level_attitude_cost(x) +
         0.5 * w_.terminal_rate * x.w.squaredNorm();
}

void AltroCost::state_terms(const QuadrotorState& x, const Eigen::Vector3d& p_ref,
                            const Eigen::Vector3d& v_ref, double wp, double wv, double ww,
                            AltroError& lx, AltroStateMatrix& lxx) const {
  lx.setZero();
  lxx.setZero();
  lx.segment<3>(0) = wp * (x.p - p_ref);
  lxx.diagonal().segment<3>(0).setConstant(wp);
  // d/dq (1 - |q_w|) = -sign(q_w) e_w; through G(q) = L(q) H its row 0 is -q_vec^T.
  const double sign = x.q.w() < 0 ? -1.0 : 1.0;
  lx.segment<3>(3) = w_.attitude * sign * x.q.vec();
  lxx.diagonal().segment<3>(3).setConstant(w_.attitude * std::abs(x.q.w()));
  lx.segment<3>(6) = wv * (x.v - v_ref);
  lxx.diagonal().segment<3>(6).setConstant(wv);
  lx.segment<3>(9) = ww * x.w;
  lxx.diagonal().segment<3>(9).setConstant(ww);
}

void AltroCost::stage_expansion(int k, const QuadrotorState& x, const Eigen::Vector4d& u,
                                AltroError& lx, Eigen::Vector4d& lu, AltroStateMatrix& lxx,
                                Eigen::Matrix4d& luu) const {
  state_terms(x, ref_->p[k], ref_->v[k], w_.position, ref_->has_velocity ? w_.velocity : 0.0,
              w_.rate, lx, lxx);
  lu = w_.thrust * (u.array() - hover_).matrix();
  luu = w_.thrust * Eigen::Matrix4d::Identity();
}

void AltroCost::terminal_expansion(const QuadrotorState& x, AltroError& lx,
                                   AltroStateMatrix& lxx) const {
  state_terms(x, ref_->goal, Eigen::Vector3d::Zero(), w_.terminal_position, w_.terminal_velocity,
              w_.terminal_rate, lx, lxx);
}

}  // namespace mpb

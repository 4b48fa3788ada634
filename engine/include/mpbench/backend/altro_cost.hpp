#pragma once
// The ALTRO objective: track the reference (position, plus velocity when the front-end gave
// one), keep body rates small, thrusts near hover and the attitude near level, and a strong
// terminal cost to arrive at rest at the plan's end. Expansions are in the 12-D error state;
// the attitude term 1 - |q_ref . q| (Jackson et al.) has the error-state Hessian
// G^T (d2l/dq2) G - (q . dl/dq) I, which is positive for this cost.
#include <Eigen/Core>

#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/backend/altro_reference.hpp"

namespace mpb {

struct AltroCostWeights {
  double position = 10.0;           // 1/m^2 per knot
  double velocity = 1.0;            // s^2/m^2 per knot; only when the reference has velocities
  double attitude = 1.0;            // on 1 - |q . level|
  double rate = 0.1;                // s^2/rad^2 on body rates
  double thrust = 0.1;              // 1/N^2 on each rotor's deviation from hover
  double terminal_position = 1000;  // at the goal
  double terminal_velocity = 100;   // to arrive at rest
  double terminal_rate = 10;
};

class AltroCost {
 public:
  AltroCost(const AltroReference& reference, const AltroCostWeights& weights, double hover_thrust)
      : ref_(&reference), w_(weights), hover_(hover_thrust) {}

  double stage(int k, const QuadrotorState& x, const Eigen::Vector4d& u) const;
  double terminal(const QuadrotorState& x) const;
  // Gradient and Hessian in (dx, du); overwrite the outputs.
  void stage_expansion(int k, const QuadrotorState& x, const Eigen::Vector4d& u, AltroError& lx,
                       Eigen::Vector4d& lu, AltroStateMatrix& lxx, Eigen::Matrix4d& luu) const;
  void terminal_expansion(const QuadrotorState& x, AltroError& lx, AltroStateMatrix& lxx) const;

 private:
  void state_terms(const QuadrotorState& x, const Eigen::Vector3d& p_ref,
                   const Eigen::Vector3d& v_ref, double wp, double wv, double ww, AltroError& lx,
                   AltroStateMatrix& lxx) const;
  const AltroReference* ref_;
  AltroCostWeights w_;
  double hover_;
};

}  // namespace mpb

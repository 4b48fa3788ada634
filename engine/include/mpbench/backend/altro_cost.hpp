#pragma once
// The ALTRO objective: track the reference (position, plus velocity when the front-end gave
// one), keep body rates small, rotor thrusts near hover and changing slowly, the attitude near
// level, and a strong terminal cost to arrive at rest, hovering, at the plan's end. The thrust
// rate term is the smoothness term: the body's jerk is R (w x e3 F + e3 dF/dt) / m, so small
// body rates and small thrust rates are small jerk. Expansions are in the 16-D error state; the
// attitude term 1 - |q_w| (Jackson et al.) has the error-state Hessian |q_w| I, positive here.
#include <Eigen/Core>

#include "mpbench/backend/altro_dynamics.hpp"
#include "mpbench/backend/altro_reference.hpp"

namespace mpb {

struct AltroCostWeights {
  double position = 0.1;            // 1/m^2 per knot (loose: the corridor keeps it safe)
  double velocity = 0.01;           // s^2/m^2 per knot; only when the reference has velocities
  double attitude = 1.0;            // on 1 - |q . level|
  double rate = 10.0;               // s^2/rad^2 on body rates (jerk ~ g |w_xy|)
  double thrust = 0.1;              // 1/N^2 on each rotor's deviation from hover
  double thrust_rate = 0.1;         // s^2/N^2 on each rotor's thrust rate
  double terminal_position = 1000;  // at the goal
  double terminal_velocity = 100;   // to arrive at rest
  double terminal_rate = 10;
  double terminal_thrust = 10;  // ... hovering, so the acceleration ends at zero
};

class AltroCost {
 public:
  AltroCost(const AltroReference& reference, const AltroCostWeights& weights, double hover_thrust)
      : ref_(&reference), w_(weights), hover_(hover_thrust) {}

  // Stage k: state at knot k and the thrust rate over interval k.
  double stage(int k, const AltroState& x, const Eigen::Vector4d& u) const;
  double terminal(const AltroState& x) const;
  // Gradient and Hessian in (dx, du); overwrite the outputs.
  void stage_expansion(int k, const AltroState& x, const Eigen::Vector4d& u, AltroError& lx,
                       Eigen::Vector4d& lu, AltroStateMatrix& lxx, Eigen::Matrix4d& luu) const;
  void terminal_expansion(const AltroState& x, AltroError& lx, AltroStateMatrix& lxx) const;

 private:
  struct StateWeights {
    double position, velocity, rate, thrust;
  };
  double state_cost(const AltroState& x, const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref,
                    const StateWeights& w) const;
  void state_terms(const AltroState& x, const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref,
                   const StateWeights& w, AltroError& lx, AltroStateMatrix& lxx) const;
  StateWeights stage_weights() const;
  StateWeights terminal_weights() const;

  const AltroReference* ref_;
  AltroCostWeights w_;
  double hover_;
};

}  // namespace mpb

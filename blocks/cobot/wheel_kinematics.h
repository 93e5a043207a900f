#pragma once
/// WheelKinematics: the closed-form route of SPEC 2.9 in one block, prototype operator
/// (eqs. (5.1), (5.2) / S-37, S-38). Same numbers as WheelTangent + WheelCurvature +
/// WheelSpeed + SteeringRate + RefWheelPosition + Atan2 (SPEC A.1: equal to rounding).
///
///   v_i = [T_1, T_2] + l_i' e_r,i + l_i omega_i e_t,i                                  S-48
///   a_i = [kN_1, kN_2] + (l_i'' - l_i omega_i^2) e_r,i + (2 l_i' omega_i + l_i omega_i') e_t,i
///                                                                                    S-49
///   sigma_i = 1/|v_i|,  u_i = U |v_i|                                                  S-41
///   t_i = v_i/|v_i|                                                                    S-42
///   kappa_i n_i = a_i/|v_i|^2 - (v_i . a_i) v_i/|v_i|^4                                S-44
///   phi_dot_i = U (v_i x a_i)/|v_i|^2                                                  S-46
///   phi_i = atan2(t_i,y, t_i,x) in (-pi, pi]                                     S-47, S-75
///   r_i = [X, Y] + l_i e_r,i                                                           S-73
///
/// with psi_i = R_3/l_u + alpha_i, e_r,i = [cos psi_i, sin psi_i], e_t,i = [-sin psi_i,
/// cos psi_i], omega_i = T_3/l_u + alpha_i', omega_i' = kN_3/l_u + alpha_i''.
///
/// phi_i, the world steering angle, is for checking only (SPEC 3.6).
///
/// Parameter l_u [m/rad] (> 0). Stateless. Feedthrough: r_i from R, E; t_i, sigma_i, phi_i
/// from R, T, E, dE; u_i from those and U; kn_i from R, T, kN, E, dE, ddE; phi_dot_i from all.
/// Every output but r_i throws std::domain_error when |v_i| < 1e-9 (SPEC 2.9 guard). The
/// closed form is evaluated once per evaluation, in two cached stages that follow the
/// feedthrough: `first` (from R, T, E, dE: v_i, t_i, sigma_i, phi_i, |v_i|) and `second`
/// (adds kN, ddE: a_i, kappa_i n_i, v_i x a_i); u_i and phi_dot_i multiply by U.

#include <string>

#include "blocks/cobot/resize_kinematics.h"
#include "blocks/cobot/wheel_geometry.h"
#include "engine/model/block.h"

namespace blocks {

class WheelKinematics final : public engine::Block {
 public:
  /// l_u: unit constant [m/rad], > 0 (engine::ParameterError otherwise).
  WheelKinematics(std::string id, double l_u);
  /// Unit constant l_u [m/rad].
  double l_u() const { return geometry_.l_u(); }

 private:
  void calc_t(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_kn(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_sigma(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_u(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_phi_dot(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_r(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_phi(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_first(const engine::Eval& ev, cobot::ClosedFormFirst& f) const;
  void calc_second(const engine::Eval& ev, cobot::WheelKinematics& k) const;

  cobot::PrototypeGeometry geometry_;  // r_i only; the other outputs use the closed form
  engine::InputPort R_, T_, kN_, E_, dE_, ddE_, U_;
  engine::CacheSlot<cobot::ClosedFormFirst> first_;  // from R, T, E, dE
  engine::CacheSlot<cobot::WheelKinematics> second_;  // from R, T, kN, E, dE, ddE; U = 1
};

}  // namespace blocks

#pragma once
/// The "operate" half of Fig 2.14 (SPEC 4.14, 8.5): joint motors and the position-error check.
/// Doc B gives no drive data; the axis speed limits are SPEC 8.6's (provisional), the motor
/// model and its constants are parameters.
///
/// JointMotor: per axis (element-wise), the commanded joint rate u limited to the axis speed:
///   order 1:  q' = sat(K u, -v_max, v_max)                      (velocity-source drive)
///   order 2:  tau w' = sat(K u, -v_max, v_max) - w,  q' = w      (first-order speed loop)
/// u is the joint rate command (the Pid output), q the joint position, qd = q' the joint rate;
/// n from v_max or q0, else from u. States "q" (initial q0) and, for order 2, "w" (initial 0).
/// q has no feedthrough; qd feeds through from u for order 1 (it is sat(K u)) and not for
/// order 2 (it is the state w). |qd| <= v_max in both.
///
/// PositionErrorCheck: the check of Fig 2.14, actual vs planned TCP position: p_ref the
/// planned (computed) position, p the actual one (FK of the actual joints), e = p_ref - p,
/// err = |e| and match = 1 while err <= tol, else 0 ("repeat until equal"). Stateless; every
/// output feeds through from both inputs.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks::arm {

class JointMotor final : public engine::Block {
 public:
  /// Every field is given (the factory applies the documented defaults).
  struct Params {
    int order = 0;             ///< 1 or 2
    double gain = 0.0;         ///< K
    double tau = 0.0;          ///< s, order 2
    Eigen::VectorXd v_max;     ///< per axis (> 0), or one for every axis
    Eigen::VectorXd q0;        ///< per axis, or one for every axis
  };
  JointMotor(std::string id, Params p);
  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;

 private:
  double limited(const engine::Eval& ev, Eigen::Index j) const;
  void calc_q(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_qd(const engine::Eval& ev, engine::VectorRef y) const;

  Params p_;
  engine::InputPort u_;
  engine::OutputPort q_out_, qd_out_;
  engine::StateSlot q_, w_;
};

class PositionErrorCheck final : public engine::Block {
 public:
  PositionErrorCheck(std::string id, double tol);

 private:
  void calc_e(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_err(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_match(const engine::Eval& ev, engine::VectorRef y) const;
  double tol_;
  engine::InputPort p_ref_, p_;
};

}  // namespace blocks::arm

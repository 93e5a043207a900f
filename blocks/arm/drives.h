#pragma once
/// The "operate" half of Fig 2.14 (SPEC 4.14, 8.5): joint motors and the position-error check.
/// Doc B gives no drive data; the axis speed limits are SPEC 8.6's (provisional), the motor
/// model and its constants are parameters.
///
/// JointMotor: per axis (element-wise), the commanded joint rate u limited to the axis speed:
///   order 1:  q' = sat(K u, -v_max, v_max)                      (velocity-source drive)
///   order 2:  tau w' = sat(K u, -v_max, v_max) - w,  q' = w      (first-order speed loop)
///   port  dir  size           unit    symbol
///   u     in   n (inherited)  –       joint rate command (the Pid output)
///   q     out  n              rad, m  q   joint position (state)
///   qd    out  n              rad/s   q'  joint rate
/// States "q" (initial q0) and, for order 2, "w" (initial 0). q has no feedthrough; qd feeds
/// through from u for order 1 (it is sat(K u)) and not for order 2 (it is the state w).
/// |qd| <= v_max in both.
///
/// PositionErrorCheck: the check of Fig 2.14, actual vs planned TCP position.
///   port   dir  size  unit  symbol
///   p_ref  in   3     m     planned (computed) position
///   p      in   3     m     actual position (FK of the actual joints)
///   e      out  3     m     p_ref - p
///   err    out  1     m     |p_ref - p|
///   match  out  1     –     1 while |p_ref - p| <= tol, else 0 ("repeat until equal")
/// Stateless; every output feeds through from both inputs.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks::arm {

class JointMotor final : public engine::Block {
 public:
  struct Params {
    int order = 1;
    double gain = 1.0;  ///< K
    double tau = 0.01;  ///< s, order 2
    Eigen::VectorXd v_max = Eigen::VectorXd::Constant(1, 1e300);  ///< per axis (> 0)
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(1);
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

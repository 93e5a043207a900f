#pragma once
/// DiscreteTransferFcn: num(z)/den(z) in descending powers of z, element-wise.
///
///   H(z) = (b0 z^n + b1 z^(n−1) + ... + bn) / (z^n + a1 z^(n−1) + ... + an)
///
/// after normalising by den[0] (≠ 0) and padding num on the left (proper: deg num <= deg den;
/// leading zeros of num do not count). Realised in direct form II, i.e. the controllable
/// canonical form of MATLAB's tf2ss / scipy.signal.tf2ss, per channel:
///   y[k]   = Σ (b_i − a_i b0) x_i[k] + b0 u[k]
///   x1[k+1] = u[k] − Σ a_i x_i[k],   x_i[k+1] = x_(i−1)[k]   (i = 2..n)
/// Discrete state x: n per input element ("channel", channel after channel), initial x0 (a
/// scalar is broadcast; n values: one per state of a scalar input; n·w for w channels).
/// out feeds through from in only when b0 ≠ 0 (deg num = deg den). Sample time (period, offset).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class DiscreteTransferFcn final : public engine::Block {
 public:
  DiscreteTransferFcn(std::string id, const Eigen::VectorXd& num, const Eigen::VectorXd& den,
                      Eigen::VectorXd x0, double period, double offset);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  /// Exact, per channel: ∂y/∂x = c, ∂y/∂u = b0; x⁺ = A x + B u in controllable canonical form.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

  /// Normalised coefficients: a (1, a1..an) and b (b0..bn, padded), descending powers.
  const Eigen::VectorXd& a() const { return a_; }
  const Eigen::VectorXd& b() const { return b_; }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd a_, b_, c_;  // c_ = b_i − a_i b0 (i = 1..n)
  int n_ = 0;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::DiscreteSlot x_;
};

}  // namespace blocks

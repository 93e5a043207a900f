#pragma once
/// UnitDelay: the input one sample period ago.
///
///   y[k] = x[k],   x[k+1] = u[k],   x[0] = x0                     (z^-1)
///
/// Discrete state x (n, initial x0, a scalar is broadcast); sample time (period, offset):
/// outputs computed at hits t = offset + k·period and held in between, x updated after them.
/// No feedthrough, so a UnitDelay breaks algebraic loops.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class UnitDelay final : public engine::Block {
 public:
  /// x0: finite (a scalar is broadcast); period > 0, 0 <= offset < period.
  UnitDelay(std::string id, Eigen::VectorXd x0, double period, double offset);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: ∂y/∂x = I; x[k+1] = u[k]: ∂x⁺/∂u = I.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd x0_;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::DiscreteSlot x_;
};

}  // namespace blocks

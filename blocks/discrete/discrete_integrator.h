#pragma once
/// DiscreteIntegrator: forward-Euler accumulation.
///
///   y[k] = x[k],   x[k+1] = x[k] + T u[k],   x[0] = x0            T = period
///
/// Discrete state x (n, initial x0, a scalar is broadcast); sample time (period, offset).
/// No feedthrough (forward Euler).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class DiscreteIntegrator final : public engine::Block {
 public:
  /// x0: finite (a scalar is broadcast); period > 0, 0 <= offset < period.
  DiscreteIntegrator(std::string id, Eigen::VectorXd x0, double period, double offset);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  /// Exact: ∂y/∂x = I; x[k+1] = x[k] + T u[k]: ∂x⁺/∂x = I, ∂x⁺/∂u = T I.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd x0_;
  double period_;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::DiscreteSlot x_;
};

}  // namespace blocks

#pragma once
/// FirstOrder: first-order low-pass (lag) 1/(τ s + 1), element-wise. The "LowPass" of the
/// feedback signal chain, Fig 7.2 (SPEC 4.10); its type and cut-off are not given (ER-30),
/// proposal P-6: first order, τ = 20 ms, sampled at 1 ms.
///
///   continuous (period = 0):  y' = (u − y) / τ,   y(0) = y0
///   discrete   (period T > 0), exact for an input held over each sample (zero-order hold):
///             y[k] = x[k],   x[k+1] = x[k] + (1 − e^(−T/τ)) (u[k] − x[k]),   x[0] = y0
///
/// State "y" (n, initial y0, a scalar is broadcast; a vector y0 fixes n): continuous, or
/// discrete with sample time (period, offset). No feedthrough in either form (y is the state;
/// the discrete y[k] depends on u up to k − 1, which is exactly the continuous filter's value
/// at t_k for a held input).
/// With start_from_input, the state is set to the input at the first major step (t0), so a
/// filter on a measured angle starts at that angle instead of y0 (memory "started"); the
/// output at t0 is then u(t0). This acts through the major step, not through feedthrough.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class FirstOrder final : public engine::Block {
 public:
  /// tau > 0 [s]; period 0 (continuous) or > 0 [s] (discrete, with 0 <= offset < period).
  FirstOrder(std::string id, double tau, Eigen::VectorXd y0, double period, double offset,
             bool start_from_input);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// Exact: y = x; continuous ẋ = (u − x)/τ, discrete x⁺ = x + g (u − x), g = 1 − e^(−T/τ).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double tau_, period_;
  double gain_ = 0.0;  // 1 − e^(−T/τ), discrete only
  bool from_input_ = false;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::StateSlot x_;
  engine::DiscreteSlot xd_;
  engine::ModeSlot started_;
};

}  // namespace blocks

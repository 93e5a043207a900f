#pragma once
/// Integrator, optionally limited and with an external reset.
///
///   ẋ = u                      (free)
///   ẋ = 0, x = lower|upper     (held at a limit while u points outward)
///   y = x
///
/// Inputs: u (n); r ("reset", 1 or n, only with external_reset); x_r ("reset_value", n, only
/// with reset_value = port); x(0) ("x0", n, only with x0 = port: external IC). Output y = x.
///
/// State x (n, initial x0, a scalar x0 is broadcast). No feedthrough: y depends on x only.
/// Limits: memory "limit" per element (0 free, +1 held at upper, −1 held at lower) and two
/// zero-crossing slots "upper", "lower": x − upper / x − lower while free, u while held there
/// (the hold ends when u points back inward). At a major step a free element that reached a
/// limit is clamped onto it (a state reset) and held if u points outward.
/// External reset: at a major step where r crossed 0 in the chosen direction since the last
/// major step (Simulink trigger rule, blocks/nonlinear/edge.h; zero-crossing slot "reset"
/// locates continuous crossings), x is reset to x_r (reset_value port) or to x0, clamped into
/// the limits. A scalar r resets every element.
/// External initial condition (Simulink's "initial condition source: external", x0 = port):
/// during the first major step (t0) the state follows input x0 (clamped into the limits), until
/// x0 has settled within that step; memory "ic_loaded" = [loaded, t0] records it. The output at t0 is then x0; x0 has no feedthrough in
/// the dependency graph (it acts through the major step), so x0 may come from blocks that
/// depend on this integrator's output only through state.

#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "blocks/nonlinear/edge.h"
#include "engine/model/block.h"

namespace blocks {

class Integrator final : public engine::Block {
 public:
  struct Options {
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    std::optional<EdgeDirection> reset;  ///< external reset direction; empty: no reset input
    bool reset_value_port = false;       ///< reset to the reset_value input instead of x0
    bool x0_port = false;                ///< take the initial state from input x0 at t0
  };

  Integrator(std::string id, Eigen::VectorXd x0, Options options);
  Integrator(std::string id, Eigen::VectorXd x0) : Integrator(std::move(id), std::move(x0), {}) {}

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  engine::Kernel derivative_kernel() const override;
  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// Only with an x0 input, a reset or limits (otherwise update_major has nothing to do).
  bool updates_at_major_steps() const override {
    return opt_.x0_port || opt_.reset.has_value() || limited_;
  }

  engine::Kernel kernel(engine::OutputPort) const override;
  /// y = x: ∂y/∂x = I. ẋ = u: ∂ẋ/∂u = I, except for an element held at a limit (ẋ = 0).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;
  /// A state exactly at a limit: whether it is held there (slope 0) or free (slope 1).
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  bool limited() const { return limited_; }

  Eigen::VectorXd x0_;
  Options opt_;
  bool limited_ = false;
  engine::InputPort in_, reset_, reset_value_, x0_in_;
  engine::OutputPort out_;
  engine::StateSlot x_;
  engine::ModeSlot limit_, reset_side_, ic_loaded_;
  engine::ZeroCrossingSlot upper_zc_, lower_zc_, reset_zc_;
};

}  // namespace blocks

#pragma once
/// Memory: the input at the previous major step (Simulink's Memory block).
///
///   y(t) = initial                          before the first major step (at t0)
///   y(t) = u(t_j)                           t_j the last major step at a time before t
///
/// Memory (modes), per element: `last`, the input at the last major step (at time t_last);
/// `held`, the input at the last major step before t_last. At a major step at t > t_last,
/// held <- last, last <- u, t_last <- t; at another major step at the same time t = t_last
/// (an event iteration, or the next pass of the same major step) only last <- u, so the last
/// value at each time wins and the output at t stays the input of an earlier time. The output
/// is held at a major step at t_last, last otherwise (minor steps and rows between major
/// steps): it is constant between major steps and changes right after each one.
/// No feedthrough: a Memory breaks an algebraic loop. No sample time of its own (continuous).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class Memory final : public engine::Block {
 public:
  /// initial: finite (a scalar is broadcast).
  Memory(std::string id, Eigen::VectorXd initial);

  void infer_sizes(engine::SizeContext& ctx) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// The output reads memory alone (the input of the previous major step): at one instant it
  /// depends on no input and no state, so there is nothing to write.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  double initial(Eigen::Index k) const { return initial_.size() == 1 ? initial_[0] : initial_[k]; }

  Eigen::VectorXd initial_;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::ModeSlot last_, held_, t_last_, started_;
};

}  // namespace blocks

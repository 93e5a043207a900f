#pragma once
/// Derivative: numerical du/dt from the inputs at the last major steps (Simulink-style).
///
///   y = (u − u_k) / (t − t_k)            while t > t_k (inside a step after major step k)
///   y = (u − u_{k−1}) / (t − t_{k−1})    at the major step t = t_k itself
///   y = 0                                before two major steps are known (e.g. at t0)
///
/// Memory: u_{k−1}, u_k (like in), [t_{k−1}, t_k] and the number of samples kept (0, 1, 2),
/// shifted at every major step; the shift leaves y unchanged at that instant, so it is not
/// reported as a change (the solver is not restarted).
/// Limitations: a first-order secant, not a true derivative: its value depends on the solver's
/// step sizes, it lags by about half a step, amplifies noise and spikes at discontinuities of u
/// (an event step can be tiny). Prefer an analytic derivative or a filtered one, s/(τs + 1),
/// as a TransferFcn. Feeds through from in.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Derivative final : public engine::Block {
 public:
  explicit Derivative(std::string id);

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  engine::InputPort in_;
  engine::ModeSlot u_prev_, u_last_, times_, count_;
};

}  // namespace blocks

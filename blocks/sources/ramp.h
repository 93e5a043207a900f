#pragma once
/// Ramp: constant `initial` until start_time, then rising with `slope`.
///
///   y(t) = initial                              for t < start_time
///          initial + slope (t − start_time)     for t >= start_time
///
/// Memory "started" (0/1, initially 0) selects the branch; it changes only at major steps
/// (at t0 from t >= start_time, later when the zero crossing g = t − start_time fires), so the
/// kink at start_time is never inside a solver step. No inputs, continuous sample time.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Ramp final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// slope [1/s], start_time [s], initial: finite.
  Ramp(std::string id, double slope, double start_time, double initial);

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double slope_, start_time_, initial_;
  engine::ModeSlot started_;
  engine::ZeroCrossingSlot at_start_;
};

}  // namespace blocks

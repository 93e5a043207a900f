#pragma once
/// SignalGenerator: a sine, square or sawtooth wave of time, amplitude A, frequency f (Hz).
///
///   sine      y = A sin(2π f t)
///   square    y = A sign(sin(2π f t)), jumps at t = k / (2f)
///   sawtooth  y = A (2 frac(f t + 1/2) − 1), 0 at t = 0 and rising, jumps at (k + 1/2) / f
///
/// Square and sawtooth keep the index of the current piece in memory "piece" (initially 0)
/// and read it, never t, to choose their branch; it changes only at major steps, when the zero
/// crossing g = t − t_jump(piece) fires or t has reached the jump, so no solver step sees a
/// jump inside it. The value at a jump is the value after it (right-continuous). The sine has
/// no memory and no zero crossing. No inputs, continuous sample time.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class SignalGenerator final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  enum class Waveform { kSine, kSquare, kSawtooth };

  /// waveform: "sine" | "square" | "sawtooth"; amplitude finite; frequency > 0 (finite).
  SignalGenerator(std::string id, const std::string& waveform, double amplitude, double frequency);

  /// Time of the jump that ends piece p (square: (p + 1) / (2f); sawtooth: (p + 1/2) / f).
  double jump_time(double p) const;

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Waveform waveform_;
  double amplitude_, frequency_;
  engine::ModeSlot piece_;
  engine::ZeroCrossingSlot next_jump_;
};

}  // namespace blocks

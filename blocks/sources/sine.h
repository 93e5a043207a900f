#pragma once
/// Sine wave (time based).
///
///   y = amplitude sin(frequency t + phase) + bias
///
/// Parameters: amplitude [–], frequency [rad/s], phase [rad], bias [–], all finite.
/// Stateless, no inputs, continuous sample time.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Sine final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  Sine(std::string id, double amplitude, double frequency, double phase, double bias);


 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double amplitude_, frequency_, phase_, bias_;
};

}  // namespace blocks

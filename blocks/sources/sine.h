#pragma once
/// Sine wave (time based).
///
///   y = amplitude sin(frequency t + phase) + bias
///
///   port  dir  size  unit  symbol
///   out   out  1     –     y
///
/// Parameters: amplitude [–], frequency [rad/s], phase [rad], bias [–], all finite.
/// Stateless, no inputs, continuous sample time.

#include <string>

#include "engine/block.h"

namespace blocks {

class Sine final : public engine::Block {
 public:
  Sine(std::string id, double amplitude = 1.0, double frequency = 1.0, double phase = 0.0,
       double bias = 0.0);

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double amplitude_, frequency_, phase_, bias_;
};

}  // namespace blocks

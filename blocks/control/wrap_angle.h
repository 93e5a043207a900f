#pragma once
/// WrapAngle: an angle wrapped into (−π, π], element-wise (SPEC 0.3). Fig 7.5's "angle
/// correction" of the steering angle error (SPEC 4.13, S-77: wrap(φ_ref^C − φ_meas^C)).
///
///   wrap(x) = x − 2π round(x / 2π)        then −π is mapped to +π         SPEC 0.3
///
/// Stateless; out feeds through from in. round() rounds halves away from zero, so the raw
/// formula gives −π for x = π and 3π; the result is moved onto the closed end +π of the
/// interval. Non-finite inputs give NaN.

#include <cmath>
#include <numbers>
#include <string>

#include "engine/model/block.h"

namespace blocks {

/// wrap(x) ∈ (−π, π], SPEC 0.3.
inline double wrap_angle(double x) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double r = x - kTwoPi * std::round(x / kTwoPi);
  if (r <= -std::numbers::pi)
    r += kTwoPi;
  if (r > std::numbers::pi)
    r -= kTwoPi;
  return r;
}

class WrapAngle final : public engine::Block {
 public:
  explicit WrapAngle(std::string id);
  /// Slope 1; where the wrapped angle jumps (an odd multiple of pi) nondifferentiable says so.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  engine::InputPort in_;
};

}  // namespace blocks

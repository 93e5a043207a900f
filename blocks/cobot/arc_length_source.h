#pragma once
/// Arc length of the workspace reference as a ramp in time, and its slope (Fig 5.7, Fig 5.1
/// "ArcLength" and "Speed").
///
///   s = s0 + U t,   U constant                                                Fig 5.7 / S-60
///
/// Outputs s (arc length of the reference motion) and U = ds/dt (signed; negative runs the
/// path backwards, SPEC 3.7).
///
/// Parameters U [m/s] (0.5, SPEC 5.1), s0 [m] (0). No inputs, no state: s is a function of
/// time only (continuous sample time), U is constant.

#include <string>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class ArcLengthSource final : public engine::Block {
 public:
  ArcLengthSource(std::string id, double U, double s0)
      : Block(std::move(id), "ArcLengthSource"), U_(U), s0_(s0) {
    declare_output("s", engine::Shape::scalar(), &ArcLengthSource::calc_s,
                   engine::Feedthrough::all(), "m", "arc length");
    declare_output("U", engine::Shape::scalar(), &ArcLengthSource::calc_U,
                   engine::Feedthrough::all(), "m/s", "workspace speed ds/dt (constant)");
  }

 private:
  void calc_s(const engine::Eval& ev, engine::VectorRef s) const {
    s[0] = s0_ + U_ * ev.t();  // s = s0 + U t, Fig 5.7 / S-60
  }
  void calc_U(const engine::Eval&, engine::VectorRef U) const { U[0] = U_; }

  double U_, s0_;
};

}  // namespace blocks

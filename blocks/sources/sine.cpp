#include "blocks/sources/sine.h"

#include "blocks/math/checks.h"
#include "engine/eval.h"

namespace blocks {

Sine::Sine(std::string id, double amplitude, double frequency, double phase, double bias)
    : Block(std::move(id), "Sine"),
      amplitude_(checks::finite("amplitude", amplitude)),
      frequency_(checks::finite("frequency", frequency)),
      phase_(checks::finite("phase", phase)),
      bias_(checks::finite("bias", bias)) {
  declare_output("out", engine::Shape::scalar(), &Sine::calc_y, engine::kNoFeedthrough);
}

void Sine::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = amplitude_ * std::sin(frequency_ * ev.t() + phase_) + bias_;
}

}  // namespace blocks

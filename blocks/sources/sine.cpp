#include "blocks/sources/sine.h"

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSineRegistration{
    {.type = "Sine",
     .category = "sources",
     .summary = "Sine wave of time",
     .params = {{"amplitude", "double", "1", "-", "peak amplitude", "", "finite"},
                {"frequency", "double", "1", "rad/s", "angular frequency", "", "finite"},
                {"phase", "double", "0", "rad", "phase at t = 0", "", "finite"},
                {"bias", "double", "0", "-", "constant added", "", "finite"}},
     .equation = "y = amplitude sin(frequency t + phase) + bias",
     .reference = "",
     .notes = "Stateless, continuous."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Sine>(id, p.get<double>("amplitude"), p.get<double>("frequency"),
                                    p.get<double>("phase"), p.get<double>("bias"));
    }};

Sine::Sine(std::string id, double amplitude, double frequency, double phase, double bias)
    : Block(std::move(id), "Sine"),
      amplitude_(checks::finite("amplitude", amplitude)),
      frequency_(checks::finite("frequency", frequency)),
      phase_(checks::finite("phase", phase)),
      bias_(checks::finite("bias", bias)) {
  declare_output("out", engine::Shape::scalar(), &Sine::calc_y, engine::kNoFeedthrough, "-", "y");
}

void Sine::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = amplitude_ * std::sin(frequency_ * ev.t() + phase_) + bias_;
}

bool Sine::output_jacobian(engine::OutputPort, const engine::Eval&, engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

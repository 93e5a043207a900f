// Chirp: a unit sine whose frequency rises linearly with time, f0 at t = 0 and f1 at t = t1.
//
//   y = sin(2π (f0 t + (f1 − f0) t² / (2 t1))),   instantaneous frequency f0 + (f1 − f0) t / t1
//
// Stateless, no inputs, continuous sample time.

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

class Chirp final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort, const engine::Eval&,
                       engine::JacobianSink&) const override {
    return true;
  }
  Chirp(std::string id, double f0, double f1, double t1)
      : Block(std::move(id), "Chirp"),
        f0_(checks::finite("f0", f0)),
        f1_(checks::finite("f1", f1)),
        t1_(t1) {
    if (!(t1_ > 0.0) || !std::isfinite(t1_))
      throw engine::ParameterError("t1", "expected a finite target time > 0 s, got " +
                                             checks::num(t1_));
    declare_output("out", engine::Shape::scalar(), &Chirp::calc_y, engine::kNoFeedthrough, "-",
                   "y, |y| <= 1");
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const double t = ev.t();
    y[0] = std::sin(2.0 * std::numbers::pi * (f0_ * t + (f1_ - f0_) * t * t / (2.0 * t1_)));
  }

  double f0_, f1_, t1_;
};

const engine::BlockRegistration kChirpRegistration{
    {.type = "Chirp",
     .category = "sources",
     .summary = "Sine sweeping linearly in frequency: f0 at t = 0, f1 at t = t1",
     .params = {{"f0", "double", "0.1", "Hz", "initial frequency", "", "finite"},
                {"f1", "double", "1", "Hz", "frequency at the target time t1", "", "finite"},
                {"t1", "double", "100", "s", "target time", "", "> 0"}},
     .equation = "y = sin(2 pi (f0 t + (f1 - f0) t^2 / (2 t1))); frequency f0 + (f1 - f0) t / t1",
     .reference = "",
     .notes = "Stateless, no feedthrough, continuous sample time. Simulink's Chirp Signal "
              "with its defaults (f0 0.1 Hz, t1 100 s, f1 1 Hz); as there, beyond t1 the "
              "frequency keeps changing at the same rate (2 f1 - f0 at 2 t1). Scalar only."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Chirp>(id, p.get<double>("f0"), p.get<double>("f1"),
                                     p.get<double>("t1"));
    }};

}  // namespace blocks

#include "blocks/sources/signal_generator.h"

#include <cfloat>
#include <cmath>
#include <numbers>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSignalGeneratorRegistration{
    {.type = "SignalGenerator",
     .category = "sources",
     .summary = "Sine, square or sawtooth wave of time",
     .params = {{"waveform", "string", "sine", "-", "sine | square | sawtooth", ""},
                {"amplitude", "double", "1", "-", "peak amplitude A", "", "finite"},
                {"frequency", "double", "1", "Hz", "frequency f", "", "> 0"}},
     .equation = "sine: y = A sin(2 pi f t); square: y = A sign(sin(2 pi f t)); sawtooth: "
                 "y = A (2 frac(f t + 1/2) - 1)",
     .reference = "",
     .notes = "Square and sawtooth: memory 'piece' (index of the current piece) switched at "
              "major steps only, when the zero crossing t - t_jump fires (jumps at k/(2f) for "
              "square, (k + 1/2)/f for sawtooth, from the integer k), so every jump is an exact "
              "event; rk4 and euler report it at the end of the step that contains it. The "
              "value at a jump is the value after it (right-continuous): square is +A at t = 0, "
              "sawtooth is 0 at t = 0 and -A just after each jump. Sine: stateless. No "
              "feedthrough, continuous sample time. Simulink's Signal Generator computes the "
              "waveform from t alone (its documentation adds a Hit Crossing block to land on "
              "the jumps); here the jumps are events. Frequency in Hz only (Simulink's default "
              "unit is rad/s); no 'random' waveform (see RandomNumber); scalar only."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<SignalGenerator>(id, p.get<std::string>("waveform"),
                                               p.get<double>("amplitude"),
                                               p.get<double>("frequency"));
    }};

SignalGenerator::SignalGenerator(std::string id, const std::string& waveform, double amplitude,
                                 double frequency)
    : Block(std::move(id), "SignalGenerator"),
      amplitude_(checks::finite("amplitude", amplitude)),
      frequency_(frequency) {
  if (waveform == "sine")
    waveform_ = Waveform::kSine;
  else if (waveform == "square")
    waveform_ = Waveform::kSquare;
  else if (waveform == "sawtooth")
    waveform_ = Waveform::kSawtooth;
  else
    throw engine::ParameterError("waveform", "expected one of sine, square, sawtooth, got '" +
                                                 waveform + "'");
  if (!(frequency_ > 0.0) || !std::isfinite(frequency_))
    throw engine::ParameterError("frequency", "expected a finite frequency > 0 Hz, got " +
                                                  checks::num(frequency_));
  declare_output("out", engine::Shape::scalar(), &SignalGenerator::calc_y, engine::kNoFeedthrough,
                 "-", "y, |y| <= A");
  if (waveform_ != Waveform::kSine) {
    piece_ = declare_mode("piece", engine::SizeRule::fixed(1), 0.0);
    next_jump_ = declare_zero_crossing("t - t_jump", engine::SizeRule::fixed(1));
  }
}

double SignalGenerator::jump_time(double p) const {
  return waveform_ == Waveform::kSquare ? (p + 1.0) / (2.0 * frequency_)
                                        : (p + 0.5) / frequency_;
}

void SignalGenerator::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  switch (waveform_) {
    case Waveform::kSine:
      y[0] = amplitude_ * std::sin(2.0 * std::numbers::pi * frequency_ * ev.t());
      return;
    case Waveform::kSquare:  // +A on even pieces, -A on odd ones (from memory, never from t)
      y[0] = std::fmod(ev.memory(piece_)[0], 2.0) == 0.0 ? amplitude_ : -amplitude_;
      return;
    case Waveform::kSawtooth:  // piece p: frac(f t + 1/2) = f t + 1/2 - p
      y[0] = amplitude_ * (2.0 * (frequency_ * ev.t() - ev.memory(piece_)[0]));
      return;
  }
}

void SignalGenerator::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  if (waveform_ == Waveform::kSine) return;  // no memory, no zero crossing
  g[0] = ev.t() - jump_time(ev.memory(piece_)[0]);
}

bool SignalGenerator::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  if (waveform_ == Waveform::kSine) return false;
  auto mem = m.memory(piece_);
  double p = mem[0];
  // As PulseGenerator: a located crossing counts for the jump it located (t past the middle
  // of the piece), a step end within a few rounding errors of a jump counts, and later jumps
  // are passed by time.
  const double start = p == 0.0 ? 0.0 : jump_time(p - 1.0);
  bool fired = ev.zero_crossing_fired(next_jump_) > 0 &&
               ev.t() >= 0.5 * (start + jump_time(p));
  for (;;) {
    const double e = jump_time(p);
    if (!(fired || ev.t() >= e - 8.0 * DBL_EPSILON * std::abs(e)))
      break;
    p += 1.0;
    fired = false;
  }
  if (mem[0] == p)
    return false;
  mem[0] = p;
  return true;
}

bool SignalGenerator::output_jacobian(engine::OutputPort, const engine::Eval&,
                                      engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

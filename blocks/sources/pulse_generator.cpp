#include "blocks/sources/pulse_generator.h"

#include <cfloat>
#include <cmath>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kPulseGeneratorRegistration{
    {.type = "PulseGenerator",
     .category = "sources",
     .summary = "Rectangular pulse train: amplitude for a fraction `duty` of each period",
     .params = {{"amplitude", "double", "1", "-", "output during a pulse", "", "finite"},
                {"period", "double", "10", "s", "pulse period", "", "> 0"},
                {"duty", "double", "0.05", "-",
                 "pulse width as a fraction of the period (Simulink's 5 % is 0.05)", "",
                 "(0, 1)"},
                {"phase_delay", "double", "0", "s", "time of the first rising edge", "",
                 ">= 0"}},
     .equation = "y = amplitude for phase_delay + k period <= t < phase_delay + (k + duty) "
                 "period (k = 0, 1, ...); y = 0 otherwise and for t < phase_delay",
     .reference = "",
     .notes = "No states; memory 'edges' (edges reached) switched at major steps only: at t0 "
              "from t, then when the zero crossing t - t_edge fires, so every edge is an exact "
              "event and no step straddles one under CVODE or without continuous states; rk4 "
              "and euler report it at the end of the step that contains it (an edge on their "
              "step grid, within a few rounding errors, counts as reached there). Edge times "
              "are phase_delay + k period (+ duty period) from the integer k, never "
              "accumulated. The value at an edge is the value after it. No feedthrough, "
              "continuous sample time. Simulink's Pulse Generator (time based) with its "
              "defaults; pulse width is a fraction here, not a percentage; scalar only."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<PulseGenerator>(id, p.get<double>("amplitude"),
                                              p.get<double>("period"), p.get<double>("duty"),
                                              p.get<double>("phase_delay"));
    }};

PulseGenerator::PulseGenerator(std::string id, double amplitude, double period, double duty,
                               double phase_delay)
    : Block(std::move(id), "PulseGenerator"),
      amplitude_(checks::finite("amplitude", amplitude)),
      period_(period),
      duty_(duty),
      phase_delay_(phase_delay) {
  if (!(period_ > 0.0) || !std::isfinite(period_))
    throw engine::ParameterError("period",
                                 "expected a finite period > 0 s, got " + checks::num(period_));
  if (!(duty_ > 0.0 && duty_ < 1.0))
    throw engine::ParameterError(
        "duty", "expected a fraction of the period with 0 < duty < 1, got " + checks::num(duty_));
  if (!(phase_delay_ >= 0.0) || !std::isfinite(phase_delay_))
    throw engine::ParameterError("phase_delay", "expected a finite delay >= 0 s, got " +
                                                    checks::num(phase_delay_));
  declare_output("out", engine::Shape::scalar(), &PulseGenerator::calc_y, engine::kNoFeedthrough,
                 "-", "amplitude during a pulse, else 0");
  edges_ = declare_mode("edges", engine::SizeRule::fixed(1), 0.0);
  next_edge_ = declare_zero_crossing("t - t_edge", engine::SizeRule::fixed(1));
}

double PulseGenerator::edge_time(double n) const {
  const double k = std::floor(n / 2.0);  // n is an integer held in a double: exact
  const double rise = phase_delay_ + k * period_;
  return n - 2.0 * k == 0.0 ? rise : rise + duty_ * period_;
}

void PulseGenerator::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const double n = ev.memory(edges_)[0];  // from memory, never from t
  y[0] = std::fmod(n, 2.0) == 1.0 ? amplitude_ : 0.0;
}

void PulseGenerator::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  g[0] = ev.t() - edge_time(ev.memory(edges_)[0]);
}

bool PulseGenerator::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  auto mem = m.memory(edges_);
  double n = mem[0];
  // A located crossing counts even if the root is a rounding error short of the edge (but
  // only for the edge it located: t past the midpoint from the edge before, so a second call
  // at the same major step does not count it again); so does a step end within a few rounding
  // errors of an edge (the fixed-step grid). Later edges are passed by time (a fixed step may
  // hold several).
  bool fired = ev.zero_crossing_fired(next_edge_) > 0 &&
               (n == 0.0 || ev.t() >= 0.5 * (edge_time(n - 1.0) + edge_time(n)));
  for (;;) {
    const double e = edge_time(n);
    if (!(fired || ev.t() >= e - 8.0 * DBL_EPSILON * std::abs(e)))
      break;
    n += 1.0;
    fired = false;
  }
  if (mem[0] == n)
    return false;
  mem[0] = n;
  return true;
}

bool PulseGenerator::output_jacobian(engine::OutputPort, const engine::Eval&,
                                     engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

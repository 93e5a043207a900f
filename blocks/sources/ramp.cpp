#include "blocks/sources/ramp.h"

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kRampRegistration{
    {.type = "Ramp",
     .category = "sources",
     .summary = "Ramp starting at start_time",
     .params = {{"slope", "double", "1", "1/s", "rate of rise after start_time", "", "finite"},
                {"start_time", "double", "0", "s", "time the ramp starts", "", "finite"},
                {"initial", "double", "0", "-", "output before start_time", "", "finite"}},
     .equation = "y = initial for t < start_time; initial + slope (t - start_time) after",
     .reference = "",
     .notes = "Memory 'started' switched at major steps only; zero crossing at t = start_time, "
              "so the kink never lies inside a solver step."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Ramp>(id, p.get<double>("slope"), p.get<double>("start_time"),
                                    p.get<double>("initial"));
    }};

Ramp::Ramp(std::string id, double slope, double start_time, double initial)
    : Block(std::move(id), "Ramp"),
      slope_(checks::finite("slope", slope)),
      start_time_(checks::finite("start_time", start_time)),
      initial_(checks::finite("initial", initial)) {
  declare_output("out", engine::Shape::scalar(), &Ramp::calc_y, engine::kNoFeedthrough, "-", "y");
  started_ = declare_mode("started", engine::SizeRule::fixed(1), 0.0);
  at_start_ = declare_zero_crossing("t - start_time", engine::SizeRule::fixed(1));
}

void Ramp::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const bool started = ev.memory(started_)[0] != 0.0;
  y[0] = initial_ + (started ? slope_ * (ev.t() - start_time_) : 0.0);
}

void Ramp::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  g[0] = ev.t() - start_time_;
}

bool Ramp::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const double started =
      (ev.zero_crossing_fired(at_start_) > 0 || ev.t() >= start_time_) ? 1.0 : 0.0;
  auto mem = m.memory(started_);
  if (mem[0] == started)
    return false;
  mem[0] = started;
  return true;
}

bool Ramp::output_jacobian(engine::OutputPort, const engine::Eval&, engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

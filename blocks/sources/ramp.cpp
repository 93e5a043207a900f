#include "blocks/sources/ramp.h"

#include "blocks/math/checks.h"
#include "engine/eval.h"

namespace blocks {

Ramp::Ramp(std::string id, double slope, double start_time, double initial)
    : Block(std::move(id), "Ramp"),
      slope_(checks::finite("slope", slope)),
      start_time_(checks::finite("start_time", start_time)),
      initial_(checks::finite("initial", initial)) {
  declare_output("out", engine::Shape::scalar(), &Ramp::calc_y, engine::kNoFeedthrough);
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

}  // namespace blocks

#include "blocks/sources/step.h"

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kStepRegistration{
    {.type = "Step",
     .category = "sources",
     .summary = "Step from `before` to `after` at t = time",
     .params = {{"time", "double", "1", "s", "step time", "", "finite"},
                {"before", "double", "0", "-", "output for t < time", "", "finite"},
                {"after", "double", "1", "-", "output for t >= time", "", "finite"}},
     .equation = "y = before for t < time; after for t >= time",
     .reference = "",
     .notes = "Memory 'stepped' switched at major steps only (at t0 from t >= time, then when "
              "the zero crossing t - time fires): the jump is never inside a step."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Step>(id, p.get<double>("time"), p.get<double>("before"),
                                    p.get<double>("after"));
    }};

Step::Step(std::string id, double time, double before, double after)
    : Block(std::move(id), "Step"),
      time_(checks::finite("time", time)),
      before_(checks::finite("before", before)),
      after_(checks::finite("after", after)) {
  declare_output("out", engine::Shape::scalar(), &Step::calc_y, engine::kNoFeedthrough, "-", "y");
  stepped_ = declare_mode("stepped", engine::SizeRule::fixed(1), 0.0);
  at_time_ = declare_zero_crossing("t - time", engine::SizeRule::fixed(1));
}

void Step::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.memory(stepped_)[0] != 0.0 ? after_ : before_;  // from memory, never from t
}

void Step::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  g[0] = ev.t() - time_;
}

bool Step::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  // A located crossing counts even if the root time is a rounding error short of `time`.
  const double stepped = (ev.zero_crossing_fired(at_time_) > 0 || ev.t() >= time_) ? 1.0 : 0.0;
  auto mem = m.memory(stepped_);
  if (mem[0] == stepped)
    return false;
  mem[0] = stepped;
  return true;
}

bool Step::output_jacobian(engine::OutputPort, const engine::Eval&, engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

#include "blocks/discrete/memory.h"

#include "blocks/discrete/sample_period.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kMemoryRegistration{
    {.type = "Memory",
     .category = "discrete",
     .summary = "The input at the previous major step",
     .ports = {},
     .params = {{"initial", "vector", "0", "-",
                 "output until the first major step's input "
                 "(a scalar is broadcast)",
                 "", "finite"}},
     .equation = "y(t) = u(t_j), t_j the last major step before t; y = initial at t0",
     .reference = "",
     .notes = "Memory 'last', 'held', 't_last', 'started'. When several major steps fall at "
              "one time (event iterations), 'previous' is the last major step at an earlier "
              "time and the last value at each time counts. No feedthrough: breaks algebraic "
              "loops. No sample time of its own: the previous major step is the solver's "
              "(every output time without continuous states). As Simulink warns for its "
              "Memory block, a changing input in a loop with a variable-step solver makes the "
              "output a staircase over the solver's steps; prefer a UnitDelay with a period."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Memory>(id, p.get<Eigen::VectorXd>("initial"));
    }};

Memory::Memory(std::string id, Eigen::VectorXd initial)
    : Block(std::move(id), "Memory"), initial_(std::move(initial)) {
  if (initial_.size() == 0)
    throw engine::ParameterError("initial", "expected a scalar or a vector");
  checks::finite("initial", Eigen::MatrixXd(initial_));
  in_ = declare_input("in", discrete_io_shape(initial_), "", "u", "inherited (n)");
  out_ = declare_output("out", discrete_io_shape(initial_), &Memory::calc_y, engine::kNoFeedthrough,
                        "", "u at the previous major step", "n");
  last_ = declare_mode("last", engine::SizeRule::like(out_), 0.0);
  held_ = declare_mode("held", engine::SizeRule::like(out_), 0.0);
  t_last_ = declare_mode("t_last", engine::SizeRule::fixed(1), 0.0);
  started_ = declare_mode("started", engine::SizeRule::fixed(1), 0.0);
}

void Memory::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

void Memory::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  if (ev.memory(started_)[0] == 0.0) {
    for (Eigen::Index k = 0; k < y.size(); ++k) y[k] = initial(k);
    return;
  }
  // At a major step at t_last the output is the value of the earlier time; after it (minor
  // steps, rows inside a step, the next major step) the input of that major step.
  const bool at_last = ev.major_step() && ev.t() <= ev.memory(t_last_)[0];
  y = at_last ? ev.memory(held_) : ev.memory(last_);
}

bool Memory::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const auto u = ev.input(in_);
  auto last = m.memory(last_);
  auto held = m.memory(held_);
  auto t_last = m.memory(t_last_);
  auto started = m.memory(started_);
  if (started[0] == 0.0) {
    for (Eigen::Index k = 0; k < u.size(); ++k) held[k] = initial(k);
    started[0] = 1.0;
    t_last[0] = ev.t();
  } else if (ev.t() > t_last[0]) {
    held = last;
    t_last[0] = ev.t();
  }
  last = u;
  // The output at this time is unchanged (initial, or the value of the earlier time): the
  // update is bookkeeping for the steps after this one.
  return false;
}

bool Memory::output_jacobian(engine::OutputPort, const engine::Eval&, engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

#include "engine/model/block.h"

#include <algorithm>

#include "engine/infra/errors.h"
#include "engine/model/eval.h"

namespace engine {

bool Feedthrough::contains(InputPort p) const {
  return all_ || std::find(ports_.begin(), ports_.end(), p) != ports_.end();
}

int Block::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

int Block::output_index(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

InputPort Block::declare_input(std::string name, Shape shape, std::string unit,
                                std::string description, std::string size_rule) {
  ENGINE_DEMAND(input_index(name) < 0);
  inputs_.push_back(
      {std::move(name), shape, std::move(unit), std::move(description), std::move(size_rule)});
  return InputPort{static_cast<int>(inputs_.size()) - 1};
}

OutputPort Block::add_output(std::string name, Shape shape, CalcFn fn, Feedthrough feedthrough,
                             std::string unit, std::string description, std::string size_rule) {
  ENGINE_DEMAND(output_index(name) < 0);
  for (InputPort p : feedthrough.ports())
    ENGINE_DEMAND(p.index >= 0 && p.index < static_cast<int>(inputs_.size()));
  outputs_.push_back({std::move(name), shape, std::move(fn), std::move(feedthrough),
                      std::move(unit), std::move(description), std::move(size_rule)});
  return OutputPort{static_cast<int>(outputs_.size()) - 1};
}

StateSlot Block::declare_state(std::string name, Eigen::VectorXd x0,
                               std::optional<SizeRule> size) {
  states_.push_back({std::move(name), std::move(x0), size});
  return StateSlot{static_cast<int>(states_.size()) - 1};
}

DiscreteSlot Block::declare_discrete_state(std::string name, Eigen::VectorXd x0,
                                           std::optional<SizeRule> size) {
  discrete_states_.push_back({std::move(name), std::move(x0), size});
  return DiscreteSlot{static_cast<int>(discrete_states_.size()) - 1};
}

ModeSlot Block::declare_mode(std::string name, SizeRule size, double initial) {
  modes_.push_back({std::move(name), size, initial});
  return ModeSlot{static_cast<int>(modes_.size()) - 1};
}

ZeroCrossingSlot Block::declare_zero_crossing(std::string name, SizeRule size) {
  zero_crossings_.push_back({std::move(name), size});
  return ZeroCrossingSlot{static_cast<int>(zero_crossings_.size()) - 1};
}

void Block::infer_sizes(SizeContext& ctx) const {
  if (ctx.num_inputs() != 1) return;
  const Shape in = ctx.input(InputPort{0});
  if (!in.known()) return;
  for (int k = 0; k < ctx.num_outputs(); ++k)
    if (!ctx.output(OutputPort{k}).known()) ctx.set_output(OutputPort{k}, in);
}

void Block::calc_derivatives(const Eval&, VectorRef) const {}
void Block::update_discrete(const Eval&, VectorRef) const {}
bool Block::output_jacobian(OutputPort, const Eval&, JacobianSink&) const { return false; }
bool Block::derivative_jacobian(const Eval&, JacobianSink&) const { return false; }
bool Block::discrete_jacobian(const Eval&, JacobianSink&) const { return false; }
std::string Block::nondifferentiable(const Eval&) const { return ""; }
void Block::calc_zero_crossings(const Eval&, VectorRef) const {}
bool Block::update_major(const Eval&, MajorStep&) const { return false; }

void SizeContext::set_output(OutputPort p, Shape s) {
  Shape& cur = out_[p.index];
  if (cur.known()) {
    if (!(cur == s) && s.known())
      fail("output '" + block_.outputs()[p.index].name + "' would be " + s.str() +
           " but is already " + cur.str());
    return;
  }
  if (s.known()) {
    cur = s;
    changed_ = true;
  }
}

void SizeContext::set_input(InputPort p, Shape s) {
  Shape& cur = in_[p.index];
  if (cur.known()) {
    if (!(cur == s) && s.known())
      fail("input '" + block_.inputs()[p.index].name + "' must be " + s.str() + ", got " +
           cur.str());
    return;
  }
  if (s.known()) {
    cur = s;
    changed_ = true;
  }
}

}  // namespace engine

#include "blocks/nonlinear/multiport_switch.h"

#include <cmath>
#include <stdexcept>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kMultiportSwitchRegistration{
    {.type = "MultiportSwitch",
     .category = "nonlinear",
     .summary = "Pass the data input in(i+1) selected by the control in1 = i (1-based)",
     .ports = {{"in2..in(N+1)", "in", "common", "", "data inputs u_2..u_(N+1)"}},
     .params = {{"inputs", "int", "3", "-", "number of data inputs N", "", ">= 1"}},
     .equation = "y = u_(i+1), i = round(u1) (halves upward), 1 <= i <= N",
     .reference = "",
     .notes = "Memory 'selected' switched at major steps only (zero crossings at the "
              "half-integer thresholds u1 - (h + 1/2), h = 0..N). A control rounding outside "
              "1..N stops the run with an error (Simulink's 'Diagnostic for default case: "
              "Error'). Simulink truncates a non-integer control toward zero; here it is "
              "rounded to the nearest integer. Feeds through from the data inputs; the control "
              "acts through memory. Data inputs share one shape."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<MultiportSwitch>(id, p.get<int>("inputs"));
    }};

MultiportSwitch::MultiportSwitch(std::string id, int inputs)
    : Block(std::move(id), "MultiportSwitch"), n_(checks::count("inputs", inputs)) {
  control_ =
      declare_input("in1", engine::Shape::scalar(), "-", "control: the data input index", "1");
  for (int i = 0; i < n_; ++i)
    data_.push_back(declare_input("in" + std::to_string(i + 2), engine::Shape::inherited(), "",
                                  "data input " + std::to_string(i + 1), "common"));
  out_ = declare_output("out", engine::Shape::inherited(), &MultiportSwitch::calc_y,
                        engine::Feedthrough(data_), "", "y, the selected data input", "common");
  selected_ = declare_mode("selected", engine::SizeRule::fixed(1), 1.0);
  thresholds_ = declare_zero_crossing("u1 - (h + 1/2)", engine::SizeRule::fixed(n_ + 1));
}

void MultiportSwitch::infer_sizes(engine::SizeContext& ctx) const {
  engine::Shape y = engine::Shape::inherited();
  int from = -1;
  for (int i = 0; i < n_; ++i) {
    const engine::Shape s = ctx.input(data_[i]);
    if (!s.known())
      continue;
    if (!y.known()) {
      y = s;
      from = i;
    } else if (!(s == y)) {
      ctx.fail("data inputs 'in" + std::to_string(from + 2) + "' and 'in" + std::to_string(i + 2) +
               "' must have the same size, got " + y.str() + " and " + s.str());
      return;
    }
  }
  if (y.known())
    ctx.set_output(out_, y);
}

void MultiportSwitch::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const int i = static_cast<int>(ev.memory(selected_)[0]);  // from memory, not from in1
  y = ev.input(data_[i - 1]);
}

void MultiportSwitch::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  const double u = ev.input(control_)[0];
  for (int h = 0; h <= n_; ++h) g[h] = u - (h + 0.5);
}

bool MultiportSwitch::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const double u = ev.input(control_)[0];
  double i = std::floor(u + 0.5);
  // A located crossing counts even when u ends a rounding error short of the threshold.
  for (int h = 0; h <= n_; ++h) {
    const int fired = ev.zero_crossing_fired(thresholds_, h);
    if (fired > 0 && i == h)
      i = h + 1;
    else if (fired < 0 && i == h + 1)
      i = h;
  }
  if (!(i >= 1.0 && i <= n_))
    throw std::domain_error("control input 'in1' = " + checks::num(u) + " rounds to " +
                            checks::num(i) + ", outside the data inputs 1.." + std::to_string(n_));
  auto sel = m.memory(selected_);
  if (sel[0] == i)
    return false;
  sel[0] = i;
  return true;
}

bool MultiportSwitch::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                      engine::JacobianSink& J) const {
  const int i = static_cast<int>(ev.memory(selected_)[0]);
  for (int k = 0; k < ev.input_size(data_[i - 1]); ++k) J.input(k, data_[i - 1], k, 1.0);
  return true;
}

}  // namespace blocks

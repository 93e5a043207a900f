#include "blocks/nonlinear/switch.h"

#include "blocks/math/checks.h"
#include "blocks/math/elementwise.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSwitchRegistration{
    {.type = "Switch",
     .category = "nonlinear",
     .summary = "in1 while in2 >= threshold, else in3",
     .ports = {},
     .params = {{"threshold", "double", "0", "-", "switching threshold on in2", "", "finite"}},
     .equation = "y = u1 if u2 >= threshold else u3",
     .reference = "",
     .notes = "Memory 'pass_first' switched at major steps only (zero crossing "
              "u2 - threshold). Feeds through from in1 and in3; in2 acts through memory."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Switch>(id, p.get<double>("threshold"));
    }};

Switch::Switch(std::string id, double threshold)
    : Block(std::move(id), "Switch"), threshold_(checks::finite("threshold", threshold)) {
  u1_ = declare_input("in1", engine::Shape::inherited(), "", "u1 (passed when in2 >= threshold)");
  u2_ = declare_input("in2", engine::Shape::inherited(), "", "u2, control", "1 or as out");
  u3_ = declare_input("in3", engine::Shape::inherited(), "", "u3 (passed otherwise)", "as in1");
  out_ = declare_output("out", engine::Shape::inherited(), &Switch::calc_y, {u1_, u3_}, "", "y",
                        "common shape");
  pass_first_ = declare_mode("pass_first", engine::SizeRule::like(u2_), 0.0);
  control_ = declare_zero_crossing("u2 - threshold", engine::SizeRule::like(u2_));
}

void Switch::infer_sizes(engine::SizeContext& ctx) const {
  const engine::Shape a = ctx.input(u1_), b = ctx.input(u3_), c = ctx.input(u2_);
  if (a.known() && b.known() && !(a == b) && !a.is_scalar() && !b.is_scalar()) {
    ctx.fail("inputs 'in1' and 'in3' must have the same size (or be scalars), got " + a.str() +
             " and " + b.str());
    return;
  }
  engine::Shape y = engine::Shape::inherited();
  if (a.known() && !a.is_scalar())
    y = a;
  else if (b.known() && !b.is_scalar())
    y = b;
  else if (a.known() && b.known())
    y = engine::Shape::scalar();
  if (!y.known())
    return;
  ctx.set_output(out_, y);
  if (c.known() && c.size() != 1 && c.size() != y.size())
    ctx.fail("control input 'in2' must be a scalar or have " + std::to_string(y.size()) +
             " elements like the output, got " + c.str());
}

void Switch::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u1 = ev.input(u1_);
  const auto u3 = ev.input(u3_);
  const auto pass = ev.memory(pass_first_);
  for (Eigen::Index k = 0; k < y.size(); ++k)
    y[k] = expand(pass, k) != 0.0 ? expand(u1, k) : expand(u3, k);  // from memory, not from u2
}

void Switch::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  g = ev.input(u2_).array() - threshold_;
}

bool Switch::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const auto u2 = ev.input(u2_);
  auto pass = m.memory(pass_first_);
  bool changed = false;
  for (Eigen::Index k = 0; k < u2.size(); ++k) {
    const int fired = ev.zero_crossing_fired(control_, static_cast<int>(k));
    const double next = fired != 0 ? (fired > 0 ? 1.0 : 0.0) : (u2[k] >= threshold_ ? 1.0 : 0.0);
    if (next != pass[k]) {
      pass[k] = next;
      changed = true;
    }
  }
  return changed;
}

bool Switch::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                             engine::JacobianSink& J) const {
  const auto pass = ev.memory(pass_first_);
  const int n1 = ev.input_size(u1_), n3 = ev.input_size(u3_);
  const int ny = ev.output_shape(out_).size();
  for (int k = 0; k < ny; ++k) {
    if (expand(pass, k) != 0.0)
      J.input(k, u1_, n1 == 1 ? 0 : k, 1.0);
    else
      J.input(k, u3_, n3 == 1 ? 0 : k, 1.0);
  }
  return true;
}

std::string Switch::nondifferentiable(const engine::Eval& ev) const {
  const auto u2 = ev.input(u2_);
  const auto pass = ev.memory(pass_first_);
  for (Eigen::Index k = 0; k < u2.size(); ++k) {
    if (u2[k] != threshold_)
      continue;
    const std::string what =
        u2.size() == 1 ? "control in2" : "control in2 element " + std::to_string(k + 1);
    return what + " at the threshold " + checks::num(threshold_) + ": " +
           (pass[k] != 0.0 ? "in1" : "in3") + " is passed (the side the switch holds)";
  }
  return "";
}

}  // namespace blocks

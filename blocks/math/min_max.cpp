#include "blocks/math/min_max.h"

#include <algorithm>

#include "blocks/math/checks.h"
#include "blocks/math/elementwise.h"
#include "blocks/math/port_names.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kMinMaxRegistration{
    {.type = "MinMax",
     .category = "math",
     .summary = "Element-wise min/max over inputs, or over the elements of one input",
     .ports = {{"in1..inN", "in", "inherited", "-", "u_i ('in' when N = 1)"}},
     .params = {{"function", "string", "min", "-", "'min' or 'max'", ""},
                {"inputs", "int", "1", "-", "number of inputs", "", ">= 1"}},
     .equation = "y = min_i u_i (element-wise); one input: y = min_k u[k]",
     .reference = "",
     .notes = "Stateless; out feeds through. No zero crossings (continuous output)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<MinMax>(id, p.get<std::string>("function"), p.get<int>("inputs"));
    }};

MinMax::MinMax(std::string id, const std::string& function, int inputs)
    : Block(std::move(id), "MinMax") {
  if (function != "min" && function != "max")
    throw engine::ParameterError("function", "expected 'min' or 'max', got '" + function + "'");
  max_ = function == "max";
  const int n = checks::count("inputs", inputs);
  for (int i = 0; i < n; ++i)
    in_.push_back(declare_input(numbered_port("in", i, n), engine::Shape::inherited(), "",
                                "u_i ('in' when N = 1)"));
  out_ = declare_output("out", n == 1 ? engine::Shape::scalar() : engine::Shape::inherited(),
                        &MinMax::calc_y, engine::Feedthrough(in_), "", "y", "common shape / 1");
}

void MinMax::infer_sizes(engine::SizeContext& ctx) const {
  if (in_.size() > 1)
    infer_elementwise(*this, ctx, out_);
}

void MinMax::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  if (in_.size() == 1) {
    const auto u = ev.input(in_[0]);
    y[0] = max_ ? u.maxCoeff() : u.minCoeff();
    return;
  }
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    double v = expand(ev.input(in_[0]), k);
    for (std::size_t i = 1; i < in_.size(); ++i) {
      const double w = expand(ev.input(in_[i]), k);
      v = max_ ? std::max(v, w) : std::min(v, w);
    }
    y[k] = v;
  }
}

namespace {

// The index the extreme comes from, as calc_y finds it (the first on ties) and whether
// another candidate ties with it.
struct Winner {
  int index = 0;
  bool tie = false;
  int tied_with = -1;
};

template <class Value>
Winner winner(int n, bool max, Value&& value) {
  Winner w;
  double v = value(0);
  for (int i = 1; i < n; ++i) {
    const double c = value(i);
    if (max ? v < c : c < v) {
      v = c;
      w.index = i;
      w.tie = false;
    } else if (c == v && !w.tie) {
      w.tie = true;
      w.tied_with = i;
    }
  }
  return w;
}

}  // namespace

bool MinMax::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                             engine::JacobianSink& J) const {
  const int n = static_cast<int>(in_.size());
  if (n == 1) {
    const auto u = ev.input(in_[0]);
    const Winner w = winner(static_cast<int>(u.size()), max_, [&](int k) { return u[k]; });
    J.input(0, in_[0], w.index, 1.0);
    return true;
  }
  const int ny = ev.output_shape(out_).size();
  for (int k = 0; k < ny; ++k) {
    const Winner w = winner(n, max_, [&](int i) { return expand(ev.input(in_[i]), k); });
    J.input(k, in_[w.index], ev.input_size(in_[w.index]) == 1 ? 0 : k, 1.0);
  }
  return true;
}

std::string MinMax::nondifferentiable(const engine::Eval& ev) const {
  const int n = static_cast<int>(in_.size());
  const std::string fn = max_ ? "max" : "min";
  if (n == 1) {
    const auto u = ev.input(in_[0]);
    const Winner w = winner(static_cast<int>(u.size()), max_, [&](int k) { return u[k]; });
    if (w.tie)
      return "elements " + std::to_string(w.index + 1) + " and " + std::to_string(w.tied_with + 1) +
             " of the input tie for the " + fn + " (" + checks::num(u[w.index]) +
             "): the slope of element " + std::to_string(w.index + 1) + " is taken";
    return "";
  }
  const int ny = ev.output_shape(out_).size();
  for (int k = 0; k < ny; ++k) {
    const Winner w = winner(n, max_, [&](int i) { return expand(ev.input(in_[i]), k); });
    if (w.tie)
      return "inputs '" + inputs()[w.index].name + "' and '" + inputs()[w.tied_with].name +
             "' tie for the " + fn + " at element " + std::to_string(k + 1) + " (" +
             checks::num(expand(ev.input(in_[w.index]), k)) + "): the slope of '" +
             inputs()[w.index].name + "' is taken";
  }
  return "";
}

}  // namespace blocks

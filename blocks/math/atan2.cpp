#include "blocks/math/atan2.h"

#include <algorithm>
#include <cmath>

#include "blocks/math/elementwise.h"
#include "engine/loading/attributes.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kAtan2Registration{
    {.type = "Atan2",
     .category = "math",
     .summary = "Four-quadrant arctangent atan2(in1, in2)",
     .ports = {},
     .params = {},
     .equation = "out = atan2(in1, in2)",
     .reference = "",
     .notes = "Stateless; out feeds through. Jumps by 2 pi on the negative x axis (see Unwrap)."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Atan2>(id);
    }};

Atan2::Atan2(std::string id) : Block(std::move(id), "Atan2") {
  y_ = declare_input("in1", engine::Shape::inherited(), "", "y (ordinate)");
  x_ = declare_input("in2", engine::Shape::inherited(), "", "x (abscissa)", "as in1 or 1");
  out_ = declare_output("out", engine::Shape::inherited(), &Atan2::calc_y, {y_, x_}, "rad",
                        "angle in (-pi, pi]", "common shape");
}

void Atan2::infer_sizes(engine::SizeContext& ctx) const {
  infer_elementwise(*this, ctx, out_);
}

void Atan2::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto yi = ev.input(y_);
  const auto xi = ev.input(x_);
  for (Eigen::Index k = 0; k < y.size(); ++k) y[k] = std::atan2(expand(yi, k), expand(xi, k));
}

bool Atan2::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                            engine::JacobianSink& J) const {
  const auto yi = ev.input(y_);
  const auto xi = ev.input(x_);
  const Eigen::Index n = std::max(yi.size(), xi.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const double a = expand(yi, k), b = expand(xi, k);
    const double r2 = a * a + b * b;
    if (r2 == 0.0)
      continue;  // the origin: no derivative (nondifferentiable says so); slope 0 taken
    const int row = static_cast<int>(k);
    J.input(row, y_, yi.size() == 1 ? 0 : row, b / r2);
    J.input(row, x_, xi.size() == 1 ? 0 : row, -a / r2);
  }
  return true;
}

std::string Atan2::nondifferentiable(const engine::Eval& ev) const {
  const auto yi = ev.input(y_);
  const auto xi = ev.input(x_);
  const Eigen::Index n = std::max(yi.size(), xi.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const double a = expand(yi, k), b = expand(xi, k);
    const std::string at = "element " + std::to_string(k + 1);
    if (a == 0.0 && b == 0.0)
      return at +
             " is at the origin (in1 = in2 = 0), where atan2 has no derivative: slope 0 "
             "is taken";
    if (a == 0.0 && b < 0.0)
      return at +
             " is on the negative x axis, where the angle jumps by 2 pi: the derivative "
             "of the side the value takes (" +
             std::string(std::signbit(a) ? "-pi" : "pi") + ") is taken";
  }
  return "";
}

}  // namespace blocks

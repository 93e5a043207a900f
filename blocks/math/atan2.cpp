#include "blocks/math/atan2.h"

#include <cmath>

#include "blocks/math/elementwise.h"
#include "engine/loading/attributes.h"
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

}  // namespace blocks

#include "blocks/math/atan2.h"

#include <cmath>

#include "blocks/math/elementwise.h"

namespace blocks {

Atan2::Atan2(std::string id) : Block(std::move(id), "Atan2") {
  y_ = declare_input("in1", engine::Shape::inherited());
  x_ = declare_input("in2", engine::Shape::inherited());
  out_ = declare_output("out", engine::Shape::inherited(), &Atan2::calc_y, {y_, x_}, "rad");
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

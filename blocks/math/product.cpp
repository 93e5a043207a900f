#include "blocks/math/product.h"

#include "blocks/math/elementwise.h"
#include "blocks/math/port_names.h"
#include "blocks/math/sum.h"
#include "engine/errors.h"
#include "engine/eval.h"

namespace blocks {

Product::Product(std::string id, const std::string& ops, int inputs)
    : Block(std::move(id), "Product") {
  const std::string list = parse_operator_list("ops", ops, "*/");
  if (inputs >= 0 && inputs != static_cast<int>(list.size()))
    throw engine::ParameterError("ops", "expected " + std::to_string(inputs) +
                                            " operators (one per input), got " +
                                            std::to_string(list.size()) + " in '" + ops + "'");
  for (std::size_t i = 0; i < list.size(); ++i) {
    divide_.push_back(list[i] == '/');
    in_.push_back(
        declare_input(numbered_port("in", static_cast<int>(i), static_cast<int>(list.size())),
                      engine::Shape::inherited()));
  }
  const engine::Shape out = in_.size() == 1 ? engine::Shape::scalar() : engine::Shape::inherited();
  out_ = declare_output("out", out, &Product::calc_y, engine::Feedthrough(in_));
}

void Product::infer_sizes(engine::SizeContext& ctx) const {
  if (in_.size() > 1)
    infer_elementwise(*this, ctx, out_);
}

void Product::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  if (in_.size() == 1) {
    const double p = ev.input(in_[0]).prod();  // y = Π_k u[k]
    y[0] = divide_[0] ? 1.0 / p : p;
    return;
  }
  y.setOnes();
  for (std::size_t i = 0; i < in_.size(); ++i) {
    const auto u = ev.input(in_[i]);
    for (Eigen::Index k = 0; k < y.size(); ++k) {
      const double v = expand(u, k);
      y[k] = divide_[i] ? y[k] / v : y[k] * v;
    }
  }
}

}  // namespace blocks

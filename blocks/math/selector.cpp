#include "blocks/math/selector.h"

#include <algorithm>

#include "blocks/math/checks.h"

namespace blocks {

Selector::Selector(std::string id, std::vector<int> indices)
    : Block(std::move(id), "Selector"), indices_(std::move(indices)) {
  if (indices_.empty())
    throw engine::ParameterError("indices", "expected at least one index");
  for (int i : indices_)
    if (i < 1)
      throw engine::ParameterError("indices",
                                   "expected 1-based indices >= 1, got " + std::to_string(i));
  in_ = declare_input("in", engine::Shape::inherited());
  out_ = declare_output("out", engine::Shape::vector(static_cast<int>(indices_.size())),
                        &Selector::calc_y, {in_});
}

void Selector::infer_sizes(engine::SizeContext& ctx) const {
  const engine::Shape u = ctx.input(in_);
  const int top = *std::max_element(indices_.begin(), indices_.end());
  if (u.known() && top > u.size())
    ctx.fail("index " + std::to_string(top) + " exceeds input 'in' of size " + u.str());
}

void Selector::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u = ev.input(in_);
  for (std::size_t j = 0; j < indices_.size(); ++j) y[j] = u[indices_[j] - 1];
}

}  // namespace blocks

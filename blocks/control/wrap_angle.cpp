#include "blocks/control/wrap_angle.h"

#include "engine/model/eval.h"

namespace blocks {

WrapAngle::WrapAngle(std::string id) : Block(std::move(id), "WrapAngle") {
  in_ = declare_input("in", engine::Shape::inherited(), "rad");
  declare_output("out", engine::Shape::inherited(), &WrapAngle::calc_y, {in_}, "rad");
}

void WrapAngle::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto x = ev.input(in_);
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = wrap_angle(x[i]);  // SPEC 0.3
}

}  // namespace blocks

#include "blocks/discrete/zero_order_hold.h"

#include "blocks/discrete/sample_period.h"
#include "engine/eval.h"

namespace blocks {

ZeroOrderHold::ZeroOrderHold(std::string id, double period, double offset)
    : Block(std::move(id), "ZeroOrderHold") {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", engine::Shape::inherited());
  declare_output("out", engine::Shape::inherited(), &ZeroOrderHold::calc_y, {in_});
}

void ZeroOrderHold::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.input(in_);  // y = u(t_k), held by the engine until the next hit
}

}  // namespace blocks

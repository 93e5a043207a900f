#include "blocks/discrete/zero_order_hold.h"

#include "blocks/discrete/sample_period.h"
#include "engine/model/eval.h"

namespace blocks {

ZeroOrderHold::ZeroOrderHold(std::string id, double period, double offset)
    : Block(std::move(id), "ZeroOrderHold") {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", engine::Shape::inherited());
  declare_output("out", engine::Shape::inherited(), &ZeroOrderHold::calc_y, {in_});
}

engine::Kernel ZeroOrderHold::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kCopyInput;
  return k;
}

void ZeroOrderHold::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(engine::OutputPort{0}), ev.kernel_args(y));  // y = u(t_k), held
}

}  // namespace blocks

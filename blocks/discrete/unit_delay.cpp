#include "blocks/discrete/unit_delay.h"

#include "blocks/discrete/sample_period.h"
#include "engine/model/eval.h"

namespace blocks {

UnitDelay::UnitDelay(std::string id, Eigen::VectorXd x0, double period, double offset)
    : Block(std::move(id), "UnitDelay"), x0_(checked_x0(x0)) {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", discrete_io_shape(x0_));
  out_ = declare_output("out", discrete_io_shape(x0_), &UnitDelay::calc_y, engine::kNoFeedthrough);
  x_ = declare_discrete_state("x", x0_, engine::SizeRule::like(out_));
}

void UnitDelay::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

engine::Kernel UnitDelay::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kDiscrete;  // x_ is the block's only discrete state
  return k;
}

void UnitDelay::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y[k] = x[k]
}

void UnitDelay::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  xd = ev.input(in_);  // x[k+1] = u[k]
}

}  // namespace blocks

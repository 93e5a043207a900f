#include "blocks/discrete/discrete_integrator.h"

#include "blocks/discrete/sample_period.h"
#include "engine/model/eval.h"

namespace blocks {

DiscreteIntegrator::DiscreteIntegrator(std::string id, Eigen::VectorXd x0, double period,
                                       double offset)
    : Block(std::move(id), "DiscreteIntegrator"), x0_(checked_x0(x0)), period_(period) {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", discrete_io_shape(x0_));
  out_ = declare_output("out", discrete_io_shape(x0_), &DiscreteIntegrator::calc_y,
                        engine::kNoFeedthrough);
  x_ = declare_discrete_state("x", x0_, engine::SizeRule::like(out_));
}

void DiscreteIntegrator::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

void DiscreteIntegrator::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.discrete_state(x_);  // y[k] = x[k]
}

void DiscreteIntegrator::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  xd += period_ * ev.input(in_);  // x[k+1] = x[k] + T u[k]
}

}  // namespace blocks

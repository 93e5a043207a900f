#include "blocks/discrete/unit_delay.h"

#include "blocks/discrete/sample_period.h"
#include "blocks/jacobian_kernels.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kUnitDelayRegistration{
    {.type = "UnitDelay",
     .category = "discrete",
     .summary = "One-sample delay z^-1",
     .ports = {},
     .params = {discrete_x0_doc(), discrete_period_doc(), discrete_offset_doc()},
     .equation = "y[k] = x[k], x[k+1] = u[k], x[0] = x0",
     .reference = "",
     .notes = "Discrete state x; sample time (period, offset), output held between hits. "
              "No feedthrough: breaks algebraic loops."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0");
      const double period = p.require<double>("period");
      return std::make_unique<UnitDelay>(id, std::move(x0), period, p.get<double>("offset"));
    }};

UnitDelay::UnitDelay(std::string id, Eigen::VectorXd x0, double period, double offset)
    : Block(std::move(id), "UnitDelay"), x0_(checked_x0(x0)) {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", discrete_io_shape(x0_), "", "u[k]", "inherited (n)");
  out_ = declare_output("out", discrete_io_shape(x0_), &UnitDelay::calc_y, engine::kNoFeedthrough,
                        "", "y[k] = u[k-1]", "n");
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

bool UnitDelay::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                                engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

bool UnitDelay::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  for (int i = 0; i < ev.input_size(in_); ++i) J.input(i, in_, i, 1.0);
  return true;
}

}  // namespace blocks

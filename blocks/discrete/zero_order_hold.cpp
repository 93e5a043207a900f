#include "blocks/discrete/zero_order_hold.h"

#include "blocks/discrete/sample_period.h"
#include "blocks/jacobian_kernels.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kZeroOrderHoldRegistration{
    {.type = "ZeroOrderHold",
     .category = "discrete",
     .summary = "Sample and hold",
     .ports = {},
     .params = {discrete_period_doc(), discrete_offset_doc()},
     .equation = "y(t) = u(t_k) for t_k <= t < t_k + period",
     .reference = "",
     .notes = "No state (the engine holds discrete outputs between hits). Feeds through at "
              "the hits."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double period = p.require<double>("period");
      return std::make_unique<ZeroOrderHold>(id, period, p.get<double>("offset"));
    }};

ZeroOrderHold::ZeroOrderHold(std::string id, double period, double offset)
    : Block(std::move(id), "ZeroOrderHold") {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", engine::Shape::inherited(), "", "u");
  declare_output("out", engine::Shape::inherited(), &ZeroOrderHold::calc_y, {in_}, "", "u(t_k)",
                 "as in");
}

engine::Kernel ZeroOrderHold::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kCopyInput;
  return k;
}

void ZeroOrderHold::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(engine::OutputPort{0}), ev.kernel_args(y));  // y = u(t_k), held
}

bool ZeroOrderHold::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                                    engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

}  // namespace blocks

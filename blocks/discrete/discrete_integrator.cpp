#include "blocks/discrete/discrete_integrator.h"

#include "blocks/discrete/sample_period.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDiscreteIntegratorRegistration{
    {.type = "DiscreteIntegrator",
     .category = "discrete",
     .summary = "Forward-Euler discrete integrator",
     .ports = {},
     .params = {discrete_x0_doc(), discrete_period_doc(), discrete_offset_doc()},
     .equation = "y[k] = x[k], x[k+1] = x[k] + T u[k], x[0] = x0",
     .reference = "",
     .notes = "Discrete state x; sample time (period, offset). No feedthrough."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0");
      const double period = p.require<double>("period");
      return std::make_unique<DiscreteIntegrator>(id, std::move(x0), period,
                                                  p.get<double>("offset"));
    }};

DiscreteIntegrator::DiscreteIntegrator(std::string id, Eigen::VectorXd x0, double period,
                                       double offset)
    : Block(std::move(id), "DiscreteIntegrator"), x0_(checked_x0(x0)), period_(period) {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", discrete_io_shape(x0_), "", "u[k]", "inherited (n)");
  out_ = declare_output("out", discrete_io_shape(x0_), &DiscreteIntegrator::calc_y,
                        engine::kNoFeedthrough, "", "y[k]", "n");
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

bool DiscreteIntegrator::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                         engine::JacobianSink& J) const {
  for (int i = 0; i < ev.output_shape(out_).size(); ++i) J.discrete_state(i, i, 1.0);
  return true;
}

bool DiscreteIntegrator::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  for (int i = 0; i < ev.input_size(in_); ++i) {
    J.discrete_state(i, i, 1.0);
    J.input(i, in_, i, period_);
  }
  return true;
}

}  // namespace blocks

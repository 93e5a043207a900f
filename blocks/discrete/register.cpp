// Registry entries (documentation + XML factory) of the discrete blocks.

#include <memory>

#include "blocks/discrete/discrete_integrator.h"
#include "blocks/discrete/unit_delay.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/register_all.h"

namespace blocks {
namespace {

using engine::Attributes;
using Made = std::unique_ptr<engine::Block>;

const engine::ParamDoc kPeriod{"period", "double", "", "s", "sample period T > 0", "0.1"};
const engine::ParamDoc kHitOffset{"offset", "double", "0", "s", "first hit, 0 <= offset < period",
                                  ""};
const engine::ParamDoc kX0{"x0", "vector", "0", "-", "initial state (a scalar is broadcast)", ""};

}  // namespace

void register_discrete(engine::Registry& r) {
  r.add({.type = "UnitDelay",
         .category = "discrete",
         .summary = "One-sample delay z^-1",
         .ports = {{"in", "in", "inherited (n)", "-", "u[k]"},
                   {"out", "out", "n", "-", "y[k] = u[k-1]"}},
         .params = {kX0, kPeriod, kHitOffset},
         .equation = "y[k] = x[k], x[k+1] = u[k], x[0] = x0",
         .reference = "",
         .notes = "Discrete state x; sample time (period, offset), output held between hits. "
                  "No feedthrough: breaks algebraic loops."},
        [](const std::string& id, Attributes& p) -> Made {
          Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0", Eigen::VectorXd::Zero(1));
          const double period = p.require<double>("period");
          return std::make_unique<UnitDelay>(id, std::move(x0), period,
                                             p.get<double>("offset", 0.0));
        });

  r.add({.type = "ZeroOrderHold",
         .category = "discrete",
         .summary = "Sample and hold",
         .ports = {{"in", "in", "inherited", "-", "u"}, {"out", "out", "as in", "-", "u(t_k)"}},
         .params = {kPeriod, kHitOffset},
         .equation = "y(t) = u(t_k) for t_k <= t < t_k + period",
         .reference = "",
         .notes = "No state (the engine holds discrete outputs between hits). Feeds through at "
                  "the hits."},
        [](const std::string& id, Attributes& p) -> Made {
          const double period = p.require<double>("period");
          return std::make_unique<ZeroOrderHold>(id, period, p.get<double>("offset", 0.0));
        });

  r.add({.type = "DiscreteIntegrator",
         .category = "discrete",
         .summary = "Forward-Euler discrete integrator",
         .ports = {{"in", "in", "inherited (n)", "-", "u[k]"}, {"out", "out", "n", "-", "y[k]"}},
         .params = {kX0, kPeriod, kHitOffset},
         .equation = "y[k] = x[k], x[k+1] = x[k] + T u[k], x[0] = x0",
         .reference = "",
         .notes = "Discrete state x; sample time (period, offset). No feedthrough."},
        [](const std::string& id, Attributes& p) -> Made {
          Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0", Eigen::VectorXd::Zero(1));
          const double period = p.require<double>("period");
          return std::make_unique<DiscreteIntegrator>(id, std::move(x0), period,
                                                      p.get<double>("offset", 0.0));
        });
}

}  // namespace blocks

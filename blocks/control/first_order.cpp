#include "blocks/control/first_order.h"

#include <cmath>

#include "blocks/continuous/initial_condition.h"
#include "blocks/discrete/sample_period.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kFirstOrderRegistration{
    {.type = "FirstOrder",
     .category = "control",
     .summary = "First-order low-pass 1/(tau s + 1), continuous or exactly discretised",
     .ports = {},
     .params = {{"tau", "double", "", "s", "time constant tau > 0 (P-6: 0.02)", "0.02", "> 0"},
                {"y0", "vector", "0", "-",
                 "initial output (a scalar is broadcast), or \"input\": start at the input "
                 "at t0",
                 ""},
                {"period", "double", "0", "s",
                 "0: continuous; > 0: discrete (exact for a held input)", "", ">= 0"},
                {"offset", "double", "0", "s",
                 "first hit, 0 <= offset < period (discrete form only)", "",
                 "0 <= offset < period"}},
     .equation = "y' = (u - y)/tau; discrete: y[k+1] = y[k] + (1 - exp(-T/tau)) (u[k] - y[k])",
     .reference = "Fig 7.2 LowPass; SPEC 4.10, P-6 (first order, 20 ms), ER-30",
     .notes = "State 'y' (continuous or discrete). No feedthrough."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double tau = p.require<double>("tau");
      Eigen::VectorXd y0 = Eigen::VectorXd::Zero(1);
      const bool from_input = p.has("y0") && p.raw("y0") == "input";
      if (!from_input)
        y0 = p.get<Eigen::VectorXd>("y0");
      const double period = p.get<double>("period");
      return std::make_unique<FirstOrder>(id, tau, std::move(y0), period, p.get<double>("offset"),
                                          from_input);
    }};

FirstOrder::FirstOrder(std::string id, double tau, Eigen::VectorXd y0, double period, double offset,
                       bool start_from_input)
    : Block(std::move(id), "FirstOrder"), tau_(tau), period_(period), from_input_(start_from_input) {
  if (!(tau_ > 0.0) || !std::isfinite(tau_))
    throw engine::ParameterError(
        "tau", "expected a finite time constant tau > 0 s, got " + checks::num(tau_));
  if (!(period_ >= 0.0) || !std::isfinite(period_))
    throw engine::ParameterError("period",
                                 "expected period = 0 (continuous) or a finite "
                                 "period > 0 s, got " +
                                     checks::num(period_));
  if (period_ == 0.0 && offset != 0.0)
    throw engine::ParameterError("offset",
                                 "an offset needs a discrete filter (period > 0), got "
                                 "offset = " +
                                     checks::num(offset) + " with period = 0");
  if (y0.size() == 0)
    throw engine::ParameterError("y0", "expected a scalar or a vector");
  checks::finite("y0", Eigen::MatrixXd(y0));
  in_ = declare_input("in", discrete_io_shape(y0), "", "u", "inherited (n)");
  out_ = declare_output("out", discrete_io_shape(y0), &FirstOrder::calc_y, engine::kNoFeedthrough,
                        "", "y", "n");
  if (period_ > 0.0) {
    set_sample_time(checked_sample_time(period_, offset));
    gain_ = -std::expm1(-period_ / tau_);  // 1 − e^(−T/τ), accurate for T << τ
    xd_ = declare_discrete_state("y", std::move(y0), engine::SizeRule::like(out_));
  } else {
    x_ = declare_state("y", std::move(y0), engine::SizeRule::like(out_));
  }
  if (from_input_)  // [started, t of the start]
    started_ = declare_mode("started", engine::SizeRule::fixed(2), 0.0);
}

bool FirstOrder::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  if (!from_input_)
    return false;
  const auto u = ev.input(in_);  // start at the input (blocks/continuous/initial_condition.h)
  return period_ > 0.0 ? load_initial_state(ev, m, started_, xd_, u)
                       : load_initial_state(ev, m, started_, x_, u);
}

void FirstOrder::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

void FirstOrder::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y = period_ > 0.0 ? ev.discrete_state(xd_) : ev.state(x_);  // y = x
}

void FirstOrder::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  xdot = (ev.input(in_) - ev.state(x_)) / tau_;  // y' = (u − y)/τ
}

void FirstOrder::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  xd += gain_ * (ev.input(in_) - xd);  // x[k+1] = x[k] + (1 − e^(−T/τ)) (u[k] − x[k])
}

bool FirstOrder::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                 engine::JacobianSink& J) const {
  for (int i = 0; i < ev.output_shape(out_).size(); ++i) {
    if (period_ > 0.0)
      J.discrete_state(i, i, 1.0);
    else
      J.state(i, i, 1.0);
  }
  return true;
}

bool FirstOrder::derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  if (period_ > 0.0)
    return true;  // no continuous states
  for (int i = 0; i < ev.input_size(in_); ++i) {
    J.input(i, in_, i, 1.0 / tau_);
    J.state(i, i, -1.0 / tau_);
  }
  return true;
}

bool FirstOrder::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  if (period_ == 0.0)
    return true;  // no discrete states
  for (int i = 0; i < ev.input_size(in_); ++i) {
    J.input(i, in_, i, gain_);
    J.discrete_state(i, i, 1.0 - gain_);
  }
  return true;
}

}  // namespace blocks

#include "blocks/control/backward_difference.h"

#include "blocks/discrete/sample_period.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kBackwardDifferenceRegistration{
    {.type = "BackwardDifference",
     .category = "control",
     .summary = "Sampled rate estimate (u[k] - u[k-1]) / T, first output 0",
     .ports = {},
     .params = {{"period", "double", "", "s", "sample period T > 0 (P-6: 0.001)", "0.001", "> 0"},
                {"offset", "double", "0", "s", "first hit, 0 <= offset < period", "",
                 "0 <= offset < period"}},
     .equation = "y[k] = (u[k] - u[k-1]) / T for k >= 1, y[0] = 0",
     .reference = "Fig 7.2 Derivative; SPEC 4.10, P-6 (backward difference), ER-30",
     .notes = "Discrete states 'u_prev' and 'primed'. Feeds through at the hits."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double period = p.require<double>("period");
      return std::make_unique<BackwardDifference>(id, period, p.get<double>("offset"));
    }};

BackwardDifference::BackwardDifference(std::string id, double period, double offset)
    : Block(std::move(id), "BackwardDifference"), period_(period) {
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", engine::Shape::inherited(), "[u]", "u[k]");
  out_ = declare_output("out", engine::Shape::inherited(), &BackwardDifference::calc_y, {in_},
                        "[u]/s", "y[k], shape of in");
  u_prev_ =
      declare_discrete_state("u_prev", Eigen::VectorXd::Zero(1), engine::SizeRule::like(out_));
  primed_ = declare_discrete_state("primed", Eigen::VectorXd::Zero(1), engine::SizeRule::fixed(1));
}

void BackwardDifference::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

void BackwardDifference::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  if (ev.discrete_state(primed_)[0] == 0.0) {
    y.setZero();  // y[0] = 0: no previous sample
    return;
  }
  y = (ev.input(in_) - ev.discrete_state(u_prev_)) / period_;  // (u[k] − u[k−1]) / T
}

void BackwardDifference::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  const auto u = ev.input(in_);
  xd.head(u.size()) = u;  // u_prev ← u[k]
  xd[u.size()] = 1.0;     // primed
}

bool BackwardDifference::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                         engine::JacobianSink& J) const {
  if (ev.discrete_state(primed_)[0] == 0.0)
    return true;  // y[0] = 0
  for (int i = 0; i < ev.input_size(in_); ++i) {
    J.input(i, in_, i, 1.0 / period_);
    J.discrete_state(i, i, -1.0 / period_);  // u_prev is the block's first discrete state
  }
  return true;
}

bool BackwardDifference::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  for (int i = 0; i < ev.input_size(in_); ++i) J.input(i, in_, i, 1.0);
  return true;
}

}  // namespace blocks

#include "blocks/discrete/discrete_transfer_fcn.h"

#include "blocks/discrete/sample_period.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDiscreteTransferFcnRegistration{
    {.type = "DiscreteTransferFcn",
     .category = "discrete",
     .summary = "Discrete transfer function num(z)/den(z), descending powers of z",
     .ports = {},
     .params = {{"num", "vector", "", "-", "numerator, descending powers of z", "[1]"},
                {"den", "vector", "", "-",
                 "denominator, descending powers of z, den[0] != 0, deg den >= deg num",
                 "[1 -0.5]"},
                {"x0", "vector", "0", "-",
                 "initial states of the direct form II (a scalar is broadcast; n per channel)", "",
                 "finite"},
                discrete_period_doc(),
                discrete_offset_doc()},
     .equation = "Y(z)/U(z) = num(z)/den(z); direct form II: y[k] = C x[k] + b0 u[k], "
                 "x[k+1] = A x[k] + B u[k] (controllable canonical form, as tf2ss)",
     .reference = "",
     .notes = "Normalised by den[0]. Discrete state: n = len(den) - 1 per input element "
              "(element-wise: each element is its own channel), x0 the direct-form-II states "
              "w[k-1]..w[k-n] (tf2ss's state order). Feedthrough only when deg num = deg den "
              "(b0 != 0); leading zeros of num do not count. Sample time (period, offset), "
              "output held between hits."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const Eigen::VectorXd num = p.require<Eigen::VectorXd>("num");
      const Eigen::VectorXd den = p.require<Eigen::VectorXd>("den");
      Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0");
      const double period = p.require<double>("period");
      return std::make_unique<DiscreteTransferFcn>(id, num, den, std::move(x0), period,
                                                   p.get<double>("offset"));
    }};

DiscreteTransferFcn::DiscreteTransferFcn(std::string id, const Eigen::VectorXd& num,
                                         const Eigen::VectorXd& den, Eigen::VectorXd x0,
                                         double period, double offset)
    : Block(std::move(id), "DiscreteTransferFcn") {
  if (den.size() == 0)
    throw engine::ParameterError("den", "expected at least one coefficient");
  checks::finite("den", Eigen::MatrixXd(den));
  if (den[0] == 0.0)
    throw engine::ParameterError("den", "expected a non-zero leading coefficient den[0], got 0");
  if (num.size() == 0)
    throw engine::ParameterError("num", "expected at least one coefficient");
  checks::finite("num", Eigen::MatrixXd(num));
  Eigen::Index lead = 0;  // leading zeros of num do not raise its degree
  while (lead + 1 < num.size() && num[lead] == 0.0) ++lead;
  const Eigen::VectorXd b = num.tail(num.size() - lead);
  if (b.size() > den.size())
    throw engine::ParameterError("num", "expected a proper transfer function (degree at most " +
                                            std::to_string(den.size() - 1) +
                                            ", the degree of den), got degree " +
                                            std::to_string(b.size() - 1));
  n_ = static_cast<int>(den.size() - 1);
  a_ = den / den[0];
  b_ = Eigen::VectorXd::Zero(n_ + 1);
  b_.tail(b.size()) = b / den[0];
  c_ = b_.tail(n_) - a_.tail(n_) * b_[0];
  set_sample_time(checked_sample_time(period, offset));
  checked_x0(x0);
  if (n_ == 0 ? x0.size() != 1 : (x0.size() != 1 && x0.size() % n_ != 0))
    throw engine::ParameterError("x0", "expected a scalar or " + std::to_string(n_) +
                                           " initial states per channel (len(den) - 1), got " +
                                           std::to_string(x0.size()) + " values");
  const engine::Shape io = n_ > 0 && x0.size() > n_
                               ? engine::Shape::vector(static_cast<int>(x0.size() / n_))
                               : engine::Shape::inherited();
  in_ = declare_input("in", io, "", "u[k], one channel per element", "inherited");
  out_ = declare_output("out", io, &DiscreteTransferFcn::calc_y,
                        b_[0] != 0.0 ? engine::Feedthrough{in_} : engine::kNoFeedthrough, "",
                        "y[k]", "as in");
  if (n_ > 0)
    x_ = declare_discrete_state("x", std::move(x0), engine::SizeRule::like(in_, n_));
}

void DiscreteTransferFcn::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

void DiscreteTransferFcn::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u = ev.input(in_);
  for (Eigen::Index c = 0; c < u.size(); ++c) {
    double v = b_[0] * u[c];  // y = C x + D u, channel c
    if (n_ > 0)
      v += c_.dot(ev.discrete_state(x_).segment(c * n_, n_));
    y[c] = v;
  }
}

void DiscreteTransferFcn::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  const auto u = ev.input(in_);
  for (Eigen::Index c = 0; c < u.size(); ++c) {
    auto x = xd.segment(c * n_, n_);
    const double w = u[c] - a_.tail(n_).dot(x);  // w[k] = u[k] - Σ a_i w[k-i]
    for (int i = n_ - 1; i > 0; --i) x[i] = x[i - 1];
    x[0] = w;
  }
}

bool DiscreteTransferFcn::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                          engine::JacobianSink& J) const {
  for (int c = 0; c < ev.input_size(in_); ++c) {
    if (b_[0] != 0.0)
      J.input(c, in_, c, b_[0]);
    for (int i = 0; i < n_; ++i)
      if (c_[i] != 0.0)
        J.discrete_state(c, c * n_ + i, c_[i]);
  }
  return true;
}

bool DiscreteTransferFcn::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  for (int c = 0; c < ev.input_size(in_) && n_ > 0; ++c) {
    const int o = c * n_;
    J.input(o, in_, c, 1.0);  // x⁺[0] = w = u - Σ a_i x[i-1]
    for (int i = 0; i < n_; ++i)
      if (a_[i + 1] != 0.0)
        J.discrete_state(o, o + i, -a_[i + 1]);
    for (int i = 1; i < n_; ++i) J.discrete_state(o + i, o + i - 1, 1.0);  // shift
  }
  return true;
}

}  // namespace blocks

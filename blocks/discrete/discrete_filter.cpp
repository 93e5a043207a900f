#include "blocks/discrete/discrete_filter.h"

#include <algorithm>

#include "blocks/discrete/sample_period.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDiscreteFilterRegistration{
    {.type = "DiscreteFilter",
     .category = "discrete",
     .summary = "IIR/FIR filter num(z^-1)/den(z^-1), ascending powers of z^-1 (as lfilter)",
     .ports = {},
     .params = {{"num", "vector", "", "-", "numerator b0, b1, ... (ascending powers of z^-1)",
                 "[0.5 0.5]"},
                {"den", "vector", "", "-",
                 "denominator a0, a1, ... (ascending powers of z^-1), a0 != 0", "[1 -0.5]"},
                discrete_period_doc(),
                discrete_offset_doc()},
     .equation = "a0 y[k] + a1 y[k-1] + ... + aN y[k-N] = b0 u[k] + b1 u[k-1] + ... + bM u[k-M]",
     .reference = "",
     .notes = "Direct form II transposed, the arithmetic of scipy.signal.lfilter (Simulink's "
              "Discrete Filter defaults to direct form II: the same filter, rounding aside). "
              "Discrete state: max(M, N) per input element (element-wise: each element is its "
              "own channel), zero initially. Feedthrough only when b0 != 0. Sample time "
              "(period, offset), output held between hits."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const Eigen::VectorXd num = p.require<Eigen::VectorXd>("num");
      const Eigen::VectorXd den = p.require<Eigen::VectorXd>("den");
      const double period = p.require<double>("period");
      return std::make_unique<DiscreteFilter>(id, num, den, period, p.get<double>("offset"));
    }};

DiscreteFilter::DiscreteFilter(std::string id, const Eigen::VectorXd& num,
                               const Eigen::VectorXd& den, double period, double offset)
    : Block(std::move(id), "DiscreteFilter") {
  if (den.size() == 0)
    throw engine::ParameterError("den", "expected at least one coefficient");
  checks::finite("den", Eigen::MatrixXd(den));
  if (den[0] == 0.0)
    throw engine::ParameterError("den", "expected a non-zero first coefficient a0, got 0");
  if (num.size() == 0)
    throw engine::ParameterError("num", "expected at least one coefficient");
  checks::finite("num", Eigen::MatrixXd(num));
  const Eigen::Index len = std::max(num.size(), den.size());
  n_ = static_cast<int>(len - 1);
  a_ = Eigen::VectorXd::Zero(len);
  b_ = Eigen::VectorXd::Zero(len);
  a_.head(den.size()) = den / den[0];  // as lfilter: b / a0, a / a0
  b_.head(num.size()) = num / den[0];
  set_sample_time(checked_sample_time(period, offset));
  in_ = declare_input("in", engine::Shape::inherited(), "", "u[k], one channel per element");
  out_ = declare_output("out", engine::Shape::inherited(), &DiscreteFilter::calc_y,
                        b_[0] != 0.0 ? engine::Feedthrough{in_} : engine::kNoFeedthrough, "",
                        "y[k]", "as in");
  if (n_ > 0)
    z_ = declare_discrete_state("z", Eigen::VectorXd::Zero(1), engine::SizeRule::like(in_, n_));
}

void DiscreteFilter::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, in_, out_);
}

void DiscreteFilter::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u = ev.input(in_);
  if (n_ == 0) {
    for (Eigen::Index c = 0; c < u.size(); ++c) y[c] = u[c] * b_[0];
    return;
  }
  const auto z = ev.discrete_state(z_);
  for (Eigen::Index c = 0; c < u.size(); ++c) y[c] = z[c * n_] + b_[0] * u[c];
}

void DiscreteFilter::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  const auto u = ev.input(in_);
  for (Eigen::Index c = 0; c < u.size(); ++c) {
    double* z = xd.data() + c * n_;
    const double x = u[c];
    const double y = z[0] + b_[0] * x;  // the output of this hit, as calc_y computes it
    for (int i = 0; i + 1 < n_; ++i) z[i] = z[i + 1] + x * b_[i + 1] - y * a_[i + 1];
    z[n_ - 1] = x * b_[n_] - y * a_[n_];
  }
}

bool DiscreteFilter::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                     engine::JacobianSink& J) const {
  for (int c = 0; c < ev.input_size(in_); ++c) {
    if (b_[0] != 0.0)
      J.input(c, in_, c, b_[0]);
    if (n_ > 0)
      J.discrete_state(c, c * n_, 1.0);
  }
  return true;
}

bool DiscreteFilter::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  for (int c = 0; c < ev.input_size(in_) && n_ > 0; ++c) {
    const int o = c * n_;
    for (int i = 0; i < n_; ++i) {
      // z⁺[i] = z[i+1] + b[i+1] u - a[i+1] (z[0] + b0 u)   (no z[i+1] for the last)
      if (i + 1 < n_)
        J.discrete_state(o + i, o + i + 1, 1.0);
      if (a_[i + 1] != 0.0)
        J.discrete_state(o + i, o, -a_[i + 1]);
      const double du = b_[i + 1] - a_[i + 1] * b_[0];
      if (du != 0.0)
        J.input(o + i, in_, c, du);
    }
  }
  return true;
}

}  // namespace blocks

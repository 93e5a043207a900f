#include "blocks/continuous/integrator.h"

#include <algorithm>
#include <cmath>

#include "blocks/continuous/initial_condition.h"
#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kIntegratorRegistration{
    {.type = "Integrator",
     .category = "continuous",
     .summary = "Integrator with optional limits and external reset",
     // Optional inputs the example instance (no reset, x0 a value) does not declare.
     .ports = {{"reset", "in", "1 or n", "-", "reset trigger r (only with external_reset)"},
               {"reset_value", "in", "n", "-",
                "value after a reset (only with reset_value=\"port\")"},
               {"x0", "in", "n", "-", "initial state, read at t0 (only with x0=\"port\")"}},
     .params = {{"x0", "vector", "0", "-",
                 "initial state (a scalar is broadcast), or \"port\": from input 'x0' at t0", "",
                 "finite, within [lower, upper]"},
                {"lower", "double", "(none: -inf)", "-", "lower limit of the state", "", "< upper"},
                {"upper", "double", "(none: +inf)", "-", "upper limit of the state", "", "> lower"},
                {"external_reset", "string", "none", "-",
                 "none | rising | falling | either: adds input 'reset'", ""},
                {"reset_value", "string", "x0", "-",
                 "x0 | port: reset to x0, or to input 'reset_value'", ""}},
     .equation = "dx/dt = u (0 while held at a limit), y = x",
     .reference = "",
     .notes = "No feedthrough. Limits: memory 'limit' (0, +1, -1) and zero crossings "
              "'upper'/'lower'; the state is clamped onto a reached limit and held while u "
              "points outward. Reset at a major step where 'reset' crossed 0 in the chosen "
              "direction since the last major step (Simulink trigger rule); zero crossing "
              "'reset' locates continuous crossings. x0=\"port\": the state is set from "
              "input 'x0' at the first major step (external initial condition)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Integrator::Options o;  // lower, upper: -inf, +inf (no limit) unless given
      Eigen::VectorXd x0 = Eigen::VectorXd::Zero(1);
      if (p.has("x0") && p.raw("x0") == "port")
        o.x0_port = true;  // the state starts from input 'x0'
      else
        x0 = p.get<Eigen::VectorXd>("x0");
      if (p.has("lower"))
        o.lower = p.require<double>("lower");
      if (p.has("upper"))
        o.upper = p.require<double>("upper");
      const std::string reset = p.get<std::string>("external_reset");
      if (reset != "none")
        o.reset = parse_edge("external_reset", reset);
      const std::string value = p.get<std::string>("reset_value");
      if (value != "x0" && value != "port")
        throw engine::ParameterError("reset_value",
                                     "expected 'x0' or 'port', got '" + value + "'");
      o.reset_value_port = value == "port";
      return std::make_unique<Integrator>(id, std::move(x0), o);
    }};

Integrator::Integrator(std::string id, Eigen::VectorXd x0, Options options)
    : Block(std::move(id), "Integrator"), x0_(std::move(x0)), opt_(options) {
  if (x0_.size() == 0)
    throw engine::ParameterError("x0", "expected a scalar or a vector");
  checks::finite("x0", Eigen::MatrixXd(x0_));
  if (std::isnan(opt_.lower) || std::isnan(opt_.upper) || !(opt_.lower < opt_.upper))
    throw engine::ParameterError("lower",
                                 "expected lower < upper, got lower = " + checks::num(opt_.lower) +
                                     ", upper = " + checks::num(opt_.upper));
  for (Eigen::Index i = 0; i < x0_.size() && !opt_.x0_port; ++i)
    if (x0_[i] < opt_.lower || x0_[i] > opt_.upper)
      throw engine::ParameterError(
          "x0", "expected x0 within [lower, upper] = [" + checks::num(opt_.lower) + ", " +
                    checks::num(opt_.upper) + "], got " + checks::num(x0_[i]));
  if (opt_.reset_value_port && !opt_.reset)
    throw engine::ParameterError("reset_value",
                                 "a reset_value port needs external_reset (rising, falling or "
                                 "either)");
  limited_ = std::isfinite(opt_.lower) || std::isfinite(opt_.upper);

  const engine::Shape n = x0_.size() > 1 ? engine::Shape::vector(static_cast<int>(x0_.size()))
                                         : engine::Shape::inherited();
  in_ = declare_input("in", n, "", "u", "n (inherited)");
  if (opt_.reset)
    reset_ = declare_input("reset", engine::Shape::inherited(), "",
                           "reset trigger r (only with external_reset)", "1 or n");
  if (opt_.reset_value_port)
    reset_value_ = declare_input("reset_value", n, "",
                                 "value after a reset (only with reset_value=\"port\")", "n");
  if (opt_.x0_port)
    x0_in_ = declare_input("x0", n, "", "initial state, read at t0 (only with x0=\"port\")", "n");
  out_ = declare_output("out", n, &Integrator::calc_y, engine::kNoFeedthrough, "", "y = x", "n");
  x_ = declare_state("x", x0_, engine::SizeRule::like(out_));
  if (limited_) {
    limit_ = declare_mode("limit", engine::SizeRule::like(out_), 0.0);
    upper_zc_ = declare_zero_crossing("upper", engine::SizeRule::like(out_));
    lower_zc_ = declare_zero_crossing("lower", engine::SizeRule::like(out_));
  }
  if (opt_.reset) {
    reset_side_ = declare_mode("reset_side", engine::SizeRule::like(reset_), kSideUnknown);
    reset_zc_ = declare_zero_crossing("reset", engine::SizeRule::like(reset_));
  }
  if (opt_.x0_port)  // [loaded, t of the load]
    ic_loaded_ = declare_mode("ic_loaded", engine::SizeRule::fixed(2), 0.0);
}

void Integrator::infer_sizes(engine::SizeContext& ctx) const {
  engine::Shape n = ctx.output(out_);
  if (!n.known())
    n = ctx.input(in_);
  if (!n.known() && opt_.reset_value_port)
    n = ctx.input(reset_value_);
  if (!n.known() && opt_.x0_port)
    n = ctx.input(x0_in_);
  if (!n.known() && ctx.final_pass())
    n = engine::Shape::scalar();  // e.g. a loop of integrators
  if (!n.known())
    return;
  ctx.set_output(out_, n);
  if (opt_.reset) {
    const engine::Shape r = ctx.input(reset_);
    if (r.known() && r.size() != 1 && r.size() != n.size())
      ctx.fail("input 'reset' must be a scalar or have " + std::to_string(n.size()) +
               " elements like the state, got " + r.str());
  }
}

engine::Kernel Integrator::kernel(engine::OutputPort p) const {
  engine::Kernel k;
  if (p == out_)
    k.op = engine::KernelOp::kState;  // x_ is the block's first state slot
  return k;
}

void Integrator::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y = x
}

engine::Kernel Integrator::derivative_kernel() const {
  engine::Kernel k;
  if (!limited_)
    k.op = engine::KernelOp::kCopyInput;  // ẋ = u; in_ is the block's first input
  return k;
}

void Integrator::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  if (!limited_) {
    engine::run_kernel(derivative_kernel(), ev.kernel_args(xdot));  // ẋ = u
    return;
  }
  xdot = ev.input(in_);  // ẋ = u
  const auto mode = ev.memory(limit_);
  for (Eigen::Index i = 0; i < xdot.size(); ++i)
    if (mode[i] != 0.0)
      xdot[i] = 0.0;  // held at a limit
}

void Integrator::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  Eigen::Index at = 0;
  if (limited_) {
    const auto x = ev.state(x_);
    const auto u = ev.input(in_);
    const auto mode = ev.memory(limit_);
    const Eigen::Index n = x.size();
    const bool hi = std::isfinite(opt_.upper), lo = std::isfinite(opt_.lower);
    for (Eigen::Index i = 0; i < n; ++i) {
      // Signs match across a switch: x − upper > 0 on arrival, u > 0 while held, and so on.
      g[i] = mode[i] > 0 ? u[i] : (hi ? x[i] - opt_.upper : -1.0);
      g[n + i] = mode[i] < 0 ? u[i] : (lo ? x[i] - opt_.lower : 1.0);
    }
    at = 2 * n;
  }
  if (opt_.reset)
    g.segment(at, ev.input_size(reset_)) = ev.input(reset_);
}

bool Integrator::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  bool changed = false;
  if (opt_.x0_port && in_initial_step(ev, m, ic_loaded_)) {
    // External initial condition (initial_condition.h), clamped into the limits.
    const auto x0 = ev.input(x0_in_);
    const auto xs = ev.state(x_);
    for (Eigen::Index i = 0; i < x0.size(); ++i) {
      const double v = std::clamp(x0[i], opt_.lower, opt_.upper);
      if (xs[i] != v) {
        m.reset_state(x_, static_cast<int>(i), v);
        changed = true;
      }
    }
    if (changed)
      return true;  // the engine re-evaluates and calls again for limits and resets
  }
  const auto x = ev.state(x_);
  const auto u = ev.input(in_);
  const Eigen::Index n = x.size();

  // External reset: edge of r since the last major step (side memory is bookkeeping only).
  bool reset_all = false;
  const int nr = opt_.reset ? ev.input_size(reset_) : 0;
  auto reset_fires = [&](int j) {
    auto side = m.memory(reset_side_);
    const int now = side_of_zero(ev.input(reset_)[j], ev.zero_crossing_fired(reset_zc_, j));
    const int edge = edge_between(side[j], now);
    side[j] = now;
    return edge_matches(*opt_.reset, edge);
  };
  if (nr == 1)
    reset_all = reset_fires(0);

  for (Eigen::Index i = 0; i < n; ++i) {
    double xi = x[i];
    const bool reset = reset_all || (nr > 1 && reset_fires(static_cast<int>(i)));
    if (reset) {
      const double target =
          opt_.reset_value_port ? ev.input(reset_value_)[i] : x0_[x0_.size() == 1 ? 0 : i];
      xi = std::clamp(target, opt_.lower, opt_.upper);
      m.reset_state(x_, static_cast<int>(i), xi);
      changed = true;
    }
    if (!limited_)
      continue;
    auto mode = m.memory(limit_);
    const double held = reset ? 0.0 : mode[i];
    const int f_up = reset ? 0 : ev.zero_crossing_fired(upper_zc_, static_cast<int>(i));
    const int f_lo = reset ? 0 : ev.zero_crossing_fired(lower_zc_, static_cast<int>(i));
    double next = held;
    double xn = xi;
    if (held > 0) {
      if (u[i] < 0 || f_up < 0)
        next = 0.0;  // input points inward again: release
    } else if (held < 0) {
      if (u[i] > 0 || f_lo > 0)
        next = 0.0;
    } else if (xi >= opt_.upper || f_up > 0) {
      xn = opt_.upper;  // reached the upper limit: clamp, hold while u pushes outward
      if (u[i] > 0)
        next = 1.0;
    } else if (xi <= opt_.lower || f_lo < 0) {
      xn = opt_.lower;
      if (u[i] < 0)
        next = -1.0;
    }
    if (xn != xi) {
      m.reset_state(x_, static_cast<int>(i), xn);
      changed = true;
    }
    if (next != mode[i]) {
      mode[i] = next;
      changed = true;
    }
  }
  return changed;
}

bool Integrator::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                                 engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

bool Integrator::derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  const int n = ev.input_size(in_);
  for (int i = 0; i < n; ++i)
    if (!limited_ || ev.memory(limit_)[i] == 0.0)
      J.input(i, in_, i, 1.0);  // free: ẋ = u; held: ẋ = 0
  return true;
}

std::string Integrator::nondifferentiable(const engine::Eval& ev) const {
  if (!limited_)
    return "";
  const auto x = ev.state(x_);
  const auto mode = ev.memory(limit_);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool at_hi = x[i] == opt_.upper, at_lo = x[i] == opt_.lower;
    if (!at_hi && !at_lo && mode[i] == 0.0)
      continue;
    const std::string what = x.size() == 1 ? "state" : "state element " + std::to_string(i + 1);
    const std::string limit = (mode[i] > 0 || (mode[i] == 0.0 && at_hi))
                                  ? "upper limit " + checks::num(opt_.upper)
                                  : "lower limit " + checks::num(opt_.lower);
    return what + " at the " + limit + ": " +
           (mode[i] != 0.0 ? "the held side (dx/dt = 0) is taken"
                           : "the free side (dx/dt = u) is taken");
  }
  return "";
}

}  // namespace blocks

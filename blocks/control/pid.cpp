#include "blocks/control/pid.h"

#include <algorithm>
#include <cmath>

#include "blocks/discrete/sample_period.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kPidRegistration{
    {.type = "Pid",
     .category = "control",
     .summary = "Parallel PID with filtered derivative, output limits and clamping "
                "anti-windup; continuous or discrete (forward Euler)",
     .ports = {},
     .params = {{"kp", "double", "0", "-", "proportional gain Kp", "", "finite"},
                {"ki", "double", "0", "1/s", "integral gain Ki", "", "finite"},
                {"kd", "double", "0", "s", "derivative gain Kd", "", "finite"},
                {"n", "double", "100", "1/s", "derivative filter coefficient N > 0", "", "> 0"},
                {"lower", "double", "(none: -inf)", "-", "lower output limit", "", "< upper"},
                {"upper", "double", "(none: +inf)", "-", "upper output limit", "", "> lower"},
                {"anti_windup", "string", "clamping", "-",
                 "clamping | none: stop integrating while saturated and the integrand "
                 "drives further out",
                 ""},
                {"period", "double", "0", "s",
                 "0: continuous; > 0: discrete, forward-Euler integrator and filter "
                 "(N period < 2)",
                 "", ">= 0"},
                {"offset", "double", "0", "s",
                 "first hit, 0 <= offset < period (discrete form only)", "",
                 "0 <= offset < period"},
                {"x0", "vector", "0", "-",
                 "initial integral term I(0) in units of u (a scalar is broadcast)", "",
                 "finite"}},
     .equation = "u = sat(Kp e + I + D); I' = Ki e (0 while clamped); D = N (Kd e - F), "
                 "F' = D, i.e. D(s) = Kd N s/(s + N). Discrete: I[k+1] = I[k] + T Ki e[k], "
                 "F[k+1] = F[k] + T D[k]",
     .reference = "Fig 7.5; SPEC 4.13 S-77 (cmd = sat(PID(e))); gains, limits: ER-30",
     .notes = "Element-wise (n from e or a vector x0). States 'integral' (always) and "
              "'filter' (Kd != 0), continuous or discrete. Continuous limits: memory "
              "'saturation' with zero crossings 'upper'/'lower' (v - limit) and, with "
              "clamping and Ki != 0, memory 'clamped' with zero crossing 'integrand'. "
              "Feedthrough e -> u exactly when Kp != 0 or Kd != 0."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Pid::Params q;  // lower, upper: -inf, +inf (no limit) unless given
      q.kp = p.get<double>("kp");
      q.ki = p.get<double>("ki");
      q.kd = p.get<double>("kd");
      q.n = p.get<double>("n");
      if (p.has("lower"))
        q.lower = p.require<double>("lower");
      if (p.has("upper"))
        q.upper = p.require<double>("upper");
      const std::string aw = p.get<std::string>("anti_windup");
      if (aw != "clamping" && aw != "none")
        throw engine::ParameterError("anti_windup",
                                     "expected 'clamping' or 'none', got '" + aw + "'");
      q.anti_windup = aw == "none" ? Pid::AntiWindup::kNone : Pid::AntiWindup::kClamping;
      q.period = p.get<double>("period");
      q.offset = p.get<double>("offset");
      q.x0 = p.get<Eigen::VectorXd>("x0");
      return std::make_unique<Pid>(id, std::move(q));
    }};

namespace {

// Side of a switching surface g = 0 after a major step: the crossing direction when the
// solver located one (+1 rising: now positive), else the sign of g, else the previous side.
bool positive_side(double g, int fired, bool was_positive) {
  if (fired > 0)
    return true;
  if (fired < 0)
    return false;
  if (g > 0.0)
    return true;
  if (g < 0.0)
    return false;
  return was_positive;
}

}  // namespace

Pid::Pid(std::string id, Params p) : Block(std::move(id), "Pid"), p_(std::move(p)) {
  checks::finite("kp", p_.kp);
  checks::finite("ki", p_.ki);
  checks::finite("kd", p_.kd);
  if (!(p_.n > 0.0) || !std::isfinite(p_.n))
    throw engine::ParameterError("n",
                                 "expected a finite derivative filter coefficient N > 0 "
                                 "1/s, got " +
                                     checks::num(p_.n));
  if (std::isnan(p_.lower) || std::isnan(p_.upper) || !(p_.lower < p_.upper))
    throw engine::ParameterError("lower",
                                 "expected lower < upper, got lower = " + checks::num(p_.lower) +
                                     ", upper = " + checks::num(p_.upper));
  if (!(p_.period >= 0.0) || !std::isfinite(p_.period))
    throw engine::ParameterError("period",
                                 "expected period = 0 (continuous) or a finite "
                                 "period > 0 s, got " +
                                     checks::num(p_.period));
  if (p_.period == 0.0 && p_.offset != 0.0)
    throw engine::ParameterError("offset",
                                 "an offset needs a discrete PID (period > 0), got "
                                 "offset = " +
                                     checks::num(p_.offset) + " with period = 0");
  checked_x0(p_.x0);
  has_filter_ = p_.kd != 0.0;
  if (discrete() && has_filter_ && !(p_.n * p_.period < 2.0))
    throw engine::ParameterError(
        "n",
        "expected n * period < 2 (the forward-Euler derivative filter is unstable "
        "otherwise), got n * period = " +
            checks::num(p_.n * p_.period) + "; hint: lower n or the period");
  limited_ = std::isfinite(p_.lower) || std::isfinite(p_.upper);
  clamp_modes_ = !discrete() && limited_ && p_.anti_windup == AntiWindup::kClamping && p_.ki != 0.0;

  const engine::Shape n = discrete_io_shape(p_.x0);
  e_ = declare_input("e", n, "", "control error e", "n (inherited)");
  const bool feeds = p_.kp != 0.0 || p_.kd != 0.0;  // v uses e now through Kp e and N Kd e
  u_ = declare_output("u", n, &Pid::calc_u,
                      feeds ? engine::Feedthrough{e_} : engine::kNoFeedthrough, "",
                      "u = sat(Kp e + I + D, lower, upper)", "n");
  const auto like_u = engine::SizeRule::like(u_);
  if (discrete()) {
    set_sample_time(checked_sample_time(p_.period, p_.offset));
    dintegral_ = declare_discrete_state("integral", p_.x0, like_u);
    if (has_filter_)
      dfilter_ = declare_discrete_state("filter", Eigen::VectorXd::Zero(1), like_u);
    return;
  }
  integral_ = declare_state("integral", p_.x0, like_u);
  if (has_filter_)
    filter_ = declare_state("filter", Eigen::VectorXd::Zero(1), like_u);
  if (limited_) {
    saturation_ = declare_mode("saturation", like_u, 0.0);
    upper_zc_ = declare_zero_crossing("upper", like_u);
    lower_zc_ = declare_zero_crossing("lower", like_u);
  }
  if (clamp_modes_) {
    clamped_ = declare_mode("clamped", like_u, 0.0);
    integrand_zc_ = declare_zero_crossing("integrand", like_u);
  }
}

void Pid::infer_sizes(engine::SizeContext& ctx) const {
  infer_like_input(ctx, e_, u_);
}

double Pid::v_of(double e, double integral, double filter) const {
  const double d = has_filter_ ? p_.n * (p_.kd * e - filter) : 0.0;  // D = N (Kd e − F)
  return p_.kp * e + integral + d;                                   // v = Kp e + I + D
}

double Pid::integral_of(const engine::Eval& ev, Eigen::Index i) const {
  return discrete() ? ev.discrete_state(dintegral_)[i] : ev.state(integral_)[i];
}

double Pid::filter_of(const engine::Eval& ev, Eigen::Index i) const {
  if (!has_filter_)
    return 0.0;
  return discrete() ? ev.discrete_state(dfilter_)[i] : ev.state(filter_)[i];
}

void Pid::calc_u(const engine::Eval& ev, engine::VectorRef u) const {
  const auto e = ev.input(e_);
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double v = v_of(e[i], integral_of(ev, i), filter_of(ev, i));
    if (discrete() || !limited_) {
      u[i] = std::clamp(v, p_.lower, p_.upper);  // u = sat(v)
      continue;
    }
    const double mode = ev.memory(saturation_)[i];  // mode-based saturation (continuous)
    u[i] = mode > 0 ? p_.upper : (mode < 0 ? p_.lower : v);
  }
}

void Pid::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  const auto e = ev.input(e_);
  const Eigen::Index n = e.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool clamped = clamp_modes_ && ev.memory(clamped_)[i] != 0.0;
    xdot[i] = clamped ? 0.0 : p_.ki * e[i];  // I' = Ki e
    if (has_filter_)
      xdot[n + i] = p_.n * (p_.kd * e[i] - ev.state(filter_)[i]);  // F' = D
  }
}

void Pid::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  const auto e = ev.input(e_);
  const Eigen::Index n = e.size();
  const double T = p_.period;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double I = xd[i], F = has_filter_ ? xd[n + i] : 0.0;
    const double v = v_of(e[i], I, F);
    const double q = p_.ki * e[i];  // integrand
    const bool clamped = p_.anti_windup == AntiWindup::kClamping &&
                         ((v > p_.upper && q > 0.0) || (v < p_.lower && q < 0.0));
    xd[i] = clamped ? I : I + T * q;  // I[k+1] = I[k] + T Ki e[k]
    if (has_filter_)
      xd[n + i] = F + T * p_.n * (p_.kd * e[i] - F);  // F[k+1] = F[k] + T D[k]
  }
}

void Pid::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  if (!limited_ || discrete())  // the discrete form clamps in calc_u: no modes, no crossings
    return;
  const auto e = ev.input(e_);
  const auto sat = ev.memory(saturation_);
  const Eigen::Index n = e.size();
  const bool hi = std::isfinite(p_.upper), lo = std::isfinite(p_.lower);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v = v_of(e[i], ev.state(integral_)[i], filter_of(ev, i));
    g[i] = hi ? v - p_.upper : -1.0;
    g[n + i] = lo ? v - p_.lower : 1.0;
    if (clamp_modes_)
      g[2 * n + i] = sat[i] != 0.0 ? p_.ki * e[i] : 1.0;  // integrand, while saturated
  }
}

bool Pid::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  if (!limited_ || discrete())  // the discrete form clamps in calc_u: no modes, no crossings
    return false;
  const auto e = ev.input(e_);
  auto sat = m.memory(saturation_);
  const bool hi = std::isfinite(p_.upper), lo = std::isfinite(p_.lower);
  bool changed = false;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const int k = static_cast<int>(i);
    const double v = v_of(e[i], ev.state(integral_)[i], filter_of(ev, i));
    const bool above =
        hi && positive_side(v - p_.upper, ev.zero_crossing_fired(upper_zc_, k), sat[i] > 0);
    const bool below =
        !above && lo &&
        !positive_side(v - p_.lower, ev.zero_crossing_fired(lower_zc_, k), !(sat[i] < 0));
    const double next = above ? 1.0 : (below ? -1.0 : 0.0);
    if (next != sat[i]) {
      sat[i] = next;
      changed = true;
    }
    if (!clamp_modes_)
      continue;
    // Clamp while saturated and the integrand Ki e drives v further out.
    const double q = p_.ki * e[i];
    const int fired = ev.zero_crossing_fired(integrand_zc_, k);
    const int sign_q = fired != 0 ? fired : (q > 0.0 ? 1 : (q < 0.0 ? -1 : 0));
    const double clamp = next != 0.0 && sign_q == static_cast<int>(next) ? 1.0 : 0.0;
    auto clamped = m.memory(clamped_);
    if (clamp != clamped[i]) {
      clamped[i] = clamp;
      changed = true;
    }
  }
  return changed;
}

namespace {

// Writes ∂(scale v_i)/∂(e, I, F) for element i of n; `discrete` selects x or xd.
void write_v(engine::JacobianSink& J, engine::InputPort e, int i, int n, double kp, double kd,
             double nf, bool filter, bool discrete, double scale) {
  const double de = kp + (filter ? nf * kd : 0.0);
  if (de != 0.0)
    J.input(i, e, i, scale * de);
  const auto x = [&](int k, double v) {
    if (discrete)
      J.discrete_state(i, k, v);
    else
      J.state(i, k, v);
  };
  x(i, scale);  // ∂v/∂I
  if (filter)
    x(n + i, -scale * nf);  // ∂v/∂F
}

}  // namespace

bool Pid::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                          engine::JacobianSink& J) const {
  const auto e = ev.input(e_);
  const int n = static_cast<int>(e.size());
  for (int i = 0; i < n; ++i) {
    bool linear = true;
    if (discrete()) {
      const double v = v_of(e[i], integral_of(ev, i), filter_of(ev, i));
      linear = !(v < p_.lower) && !(p_.upper < v);  // std::clamp passes v at the limits
    } else if (limited_) {
      linear = ev.memory(saturation_)[i] == 0.0;
    }
    if (linear)
      write_v(J, e_, i, n, p_.kp, p_.kd, p_.n, has_filter_, discrete(), 1.0);
  }
  return true;
}

bool Pid::derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  if (discrete())
    return true;  // no continuous states
  const int n = ev.input_size(e_);
  for (int i = 0; i < n; ++i) {
    const bool clamped = clamp_modes_ && ev.memory(clamped_)[i] != 0.0;
    if (!clamped && p_.ki != 0.0)
      J.input(i, e_, i, p_.ki);  // I' = Ki e
    if (has_filter_) {           // F' = N (Kd e − F)
      if (p_.kd != 0.0)
        J.input(n + i, e_, i, p_.n * p_.kd);
      J.state(n + i, n + i, -p_.n);
    }
  }
  return true;
}

bool Pid::discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const {
  if (!discrete())
    return true;  // no discrete states
  const auto e = ev.input(e_);
  const int n = static_cast<int>(e.size());
  const double T = p_.period;
  for (int i = 0; i < n; ++i) {
    const double v = v_of(e[i], integral_of(ev, i), filter_of(ev, i));
    const double q = p_.ki * e[i];
    const bool clamped = p_.anti_windup == AntiWindup::kClamping &&
                         ((v > p_.upper && q > 0.0) || (v < p_.lower && q < 0.0));
    J.discrete_state(i, i, 1.0);  // I[k+1] = I[k] (+ T Ki e[k] unless clamped)
    if (!clamped && p_.ki != 0.0)
      J.input(i, e_, i, T * p_.ki);
    if (has_filter_) {  // F[k+1] = F[k] + T N (Kd e[k] − F[k])
      J.discrete_state(n + i, n + i, 1.0 - T * p_.n);
      J.input(n + i, e_, i, T * p_.n * p_.kd);
    }
  }
  return true;
}

std::string Pid::nondifferentiable(const engine::Eval& ev) const {
  if (!limited_)
    return "";
  const auto e = ev.input(e_);
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const double v = v_of(e[i], integral_of(ev, i), filter_of(ev, i));
    const bool at_hi = v == p_.upper, at_lo = v == p_.lower;
    if (!at_hi && !at_lo)
      continue;
    const bool linear = discrete() || ev.memory(saturation_)[i] == 0.0;
    return (e.size() == 1 ? std::string("unsaturated output")
                          : "unsaturated output element " + std::to_string(i + 1)) +
           " at the " +
           (at_hi ? "upper limit " + checks::num(p_.upper)
                  : "lower limit " + checks::num(p_.lower)) +
           ": " + (linear ? "the linear side (u = v)" : "the saturated side (slope 0)") +
           " is taken";
  }
  return "";
}

}  // namespace blocks

#include "blocks/cobot/steering_motor.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "blocks/math/checks.h"
#include "blocks/continuous/initial_condition.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSteeringMotorRegistration{
    {.type = "SteeringMotor",
     .category = "cobot",
     .summary = "First-order steering drive per wheel: tau omega' = K cmd - omega, "
                "phi_c' = omega",
     // The example instance reads phi0 from its value, so it has no input 'phi0'.
     .ports = {{"phi0", "in", "n", "rad", "initial angles, read at t0 (phi0=\"port\")"}},
     .params = {{"tau", "double", "0.02", "s",
                 "motor time constant > 0 (not given in the thesis, ER-30)", "", "> 0"},
                {"gain", "double", "1", "rad/s", "rate per unit command K", "", "finite"},
                {"phi0", "vector", "0", "rad",
                 "initial angles (scalar broadcast), or \"port\": from input 'phi0' at t0", "",
                 "finite values, or \"port\""},
                {"omega0", "vector", "0", "rad/s", "initial rates", "", "finite values"}},
     .equation = "tau domega/dt = K cmd - omega, dphi_c/dt = omega",
     .reference = "Fig 7.5 (plant side, SPEC 4.13); optional replacement of the ideal "
                  "steering of Appendix B (P-7); motor data ER-30",
     .notes = "States 'phi_c', 'omega'. No feedthrough. phi0=\"port\": memory 'ic_loaded', "
              "states set at the first major step."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      SteeringMotor::Params q;
      q.tau = p.get<double>("tau");
      q.gain = p.get<double>("gain");
      if (p.has("phi0") && p.raw("phi0") == "port") {
        q.phi0_port = true;
        q.phi0 = Eigen::VectorXd::Zero(1);  // placeholder: the angles come from the input
      } else {
        q.phi0 = p.get<Eigen::VectorXd>("phi0");
      }
      q.omega0 = p.get<Eigen::VectorXd>("omega0");
      return std::make_unique<SteeringMotor>(id, std::move(q));
    }};

SteeringMotor::SteeringMotor(std::string id, Params p)
    : Block(std::move(id), "SteeringMotor"), p_(std::move(p)) {
  if (!(p_.tau > 0.0) || !std::isfinite(p_.tau))
    throw engine::ParameterError(
        "tau", "expected a finite motor time constant tau > 0 s, got " + checks::num(p_.tau));
  checks::finite("gain", p_.gain);
  for (const auto& [name, v] :
       {std::pair<const char*, const Eigen::VectorXd*>{"phi0", &p_.phi0}, {"omega0", &p_.omega0}}) {
    if (v->size() == 0)
      throw engine::ParameterError(name, "expected a scalar or a vector");
    checks::finite(name, Eigen::MatrixXd(*v));
  }
  const Eigen::Index n0 = std::max(p_.phi0_port ? 1 : p_.phi0.size(), p_.omega0.size());
  if ((!p_.phi0_port && p_.phi0.size() > 1 && p_.phi0.size() != n0) ||
      (p_.omega0.size() > 1 && p_.omega0.size() != n0))
    throw engine::ParameterError(
        "omega0", "expected as many values as phi0 (" + std::to_string(p_.phi0.size()) +
                      ") or a scalar, got " + std::to_string(p_.omega0.size()));
  const engine::Shape n =
      n0 > 1 ? engine::Shape::vector(static_cast<int>(n0)) : engine::Shape::inherited();
  cmd_ = declare_input("cmd", n, "-", "motor command (after the limiter)", "n (inherited)");
  if (p_.phi0_port)
    phi0_in_ = declare_input("phi0", n, "rad", "initial angles, read at t0 (phi0=\"port\")", "n");
  phi_out_ = declare_output("phi_c", n, &SteeringMotor::calc_phi, engine::kNoFeedthrough, "rad",
                            "body-frame steering angles (state)", "n");
  declare_output("omega", n, &SteeringMotor::calc_omega, engine::kNoFeedthrough, "rad/s",
                 "steering rates (state)", "n");
  const auto like = engine::SizeRule::like(phi_out_);
  phi_ = declare_state("phi_c", p_.phi0_port ? Eigen::VectorXd::Zero(1) : p_.phi0, like);
  omega_ = declare_state("omega", p_.omega0, like);
  if (p_.phi0_port)
    ic_loaded_ = declare_mode("ic_loaded", engine::SizeRule::fixed(2), 0.0);  // [loaded, t0]
}

void SteeringMotor::infer_sizes(engine::SizeContext& ctx) const {
  engine::Shape n = ctx.output(phi_out_);
  if (!n.known())
    n = ctx.input(cmd_);
  if (!n.known() && p_.phi0_port)
    n = ctx.input(phi0_in_);
  if (!n.known() && ctx.final_pass())
    n = engine::Shape::scalar();
  if (!n.known())
    return;
  ctx.set_output(phi_out_, n);
  ctx.set_output(engine::OutputPort{1}, n);
}

void SteeringMotor::calc_phi(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.state(phi_);  // φ^C
}

void SteeringMotor::calc_omega(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.state(omega_);  // ω
}

void SteeringMotor::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  const auto omega = ev.state(omega_);
  const Eigen::Index n = omega.size();
  xdot.head(n) = omega;                                        // φ̇^C = ω
  xdot.tail(n) = (p_.gain * ev.input(cmd_) - omega) / p_.tau;  // τ ω̇ = K cmd − ω
}

bool SteeringMotor::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  if (!p_.phi0_port)
    return false;
  return load_initial_state(ev, m, ic_loaded_, phi_, ev.input(phi0_in_));  // angles at t0
}

}  // namespace blocks

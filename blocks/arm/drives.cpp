#include "blocks/arm/drives.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "blocks/arm/dh_params.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks::arm {

using engine::Shape;

const engine::BlockRegistration kJointMotorRegistration{
    {.type = "JointMotor",
     .category = "arm",
     .summary = "Joint drive per axis: rate command limited to the axis speed, first- or "
                "second-order",
     .params = {{"order", "int", "1", "-", "1: q' = sat(K u); 2: tau w' = sat(K u) - w, q' = w",
                 "", "[1, 2]"},
                {"gain", "double", "1", "-", "K", "", "finite"},
                {"tau", "double", "0.01", "s", "speed-loop time constant (order 2)", "",
                 "> 0 with order 2"},
                {"v_max", "vector", "1e300", "rad/s",
                 "axis speed limits in `angles`/s (SPEC 8.6: 100 100 100 154 167 251 deg/s); the "
                 "default 1e300 leaves the axes unlimited",
                 "", "> 0"},
                {"q0", "vector", "0", "angles", "initial joint positions", "", "finite"},
                {"angles", "string", "rad", "-",
                 "unit of q0 and v_max: rad | deg (signals are always rad, rad/s)", "",
                 "rad | deg"}},
     .equation = "order 1: q' = sat(K u, -v_max, v_max); order 2: tau w' = sat(K u, -v_max, "
                 "v_max) - w, q' = w",
     .reference = "Fig 2.14 motor driver / motor dynamics (SPEC 4.14, 8.5); speed limits "
                  "SPEC 8.6 (provisional)",
     .notes = "States 'q' (and 'w' for order 2). q has no feedthrough; qd feeds through from "
              "u for order 1 only. Doc B gives no drive data: gain and tau are parameters."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      JointMotor::Params q;
      const double unit = angle_unit(p);
      q.order = p.get<int>("order");
      q.gain = p.get<double>("gain");
      q.tau = p.get<double>("tau");
      q.v_max = p.get<Eigen::VectorXd>("v_max") * unit;
      q.q0 = p.get<Eigen::VectorXd>("q0") * unit;
      return std::make_unique<JointMotor>(id, std::move(q));
    }};

const engine::BlockRegistration kPositionErrorCheckRegistration{
    {.type = "PositionErrorCheck",
     .category = "arm",
     .summary = "Position-error check of Fig 2.14: actual vs planned TCP position",
     .params = {{"tol", "double", "1e-4", "m", "match tolerance (> 0)", "", "> 0"}},
     .equation = "e = p_ref - p, err = |e|, match = (err <= tol)",
     .reference = "Fig 2.14 position-error check (SPEC 4.14, 8.5)",
     .notes = "Stateless; feeds through from both inputs."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<PositionErrorCheck>(id, p.get<double>("tol"));
    }};

JointMotor::JointMotor(std::string id, Params p)
    : Block(std::move(id), "JointMotor"), p_(std::move(p)) {
  if (p_.order != 1 && p_.order != 2)
    throw engine::ParameterError("order", "expected order 1 or 2, got " +
                                              std::to_string(p_.order));
  checks::finite("gain", p_.gain);
  if (p_.order == 2 && (!(p_.tau > 0.0) || !std::isfinite(p_.tau)))
    throw engine::ParameterError("tau", "expected a finite time constant tau > 0 s, got " +
                                            checks::num(p_.tau));
  for (Eigen::Index j = 0; j < p_.v_max.size(); ++j)
    if (!(p_.v_max[j] > 0.0))
      throw engine::ParameterError("v_max", "expected speed limits > 0, got " +
                                                checks::num(p_.v_max[j]) + " at element " +
                                                std::to_string(j + 1));
  checks::finite("q0", Eigen::MatrixXd(p_.q0));
  const Eigen::Index n0 = std::max(p_.v_max.size(), p_.q0.size());
  if (p_.v_max.size() == 0 || p_.q0.size() == 0 ||
      (p_.v_max.size() > 1 && p_.v_max.size() != n0) || (p_.q0.size() > 1 && p_.q0.size() != n0))
    throw engine::ParameterError("q0", "expected q0 and v_max of one length (or scalars), got " +
                                           std::to_string(p_.q0.size()) + " and " +
                                           std::to_string(p_.v_max.size()));
  const Shape n = n0 > 1 ? Shape::vector(static_cast<int>(n0)) : Shape::inherited();
  u_ = declare_input("u", n, "rad/s", "joint rate command (e.g. a Pid output)", "n");
  q_out_ = declare_output("q", n, &JointMotor::calc_q, engine::kNoFeedthrough, "rad, m",
                          "joint position", "n");
  qd_out_ = declare_output("qd", n, &JointMotor::calc_qd,
                           p_.order == 1 ? engine::Feedthrough{u_} : engine::kNoFeedthrough,
                           "rad/s", "joint rate, |qd| <= v_max", "n");
  const auto like = engine::SizeRule::like(q_out_);
  q_ = declare_state("q", p_.q0, like);
  if (p_.order == 2) w_ = declare_state("w", Eigen::VectorXd::Zero(1), like);
}

void JointMotor::infer_sizes(engine::SizeContext& ctx) const {
  Shape n = ctx.output(q_out_);
  if (!n.known()) n = ctx.input(u_);
  if (!n.known() && ctx.final_pass()) n = Shape::scalar();
  if (!n.known()) return;
  ctx.set_output(q_out_, n);
  ctx.set_output(qd_out_, n);
}

double JointMotor::limited(const engine::Eval& ev, Eigen::Index j) const {
  const double v = p_.v_max.size() == 1 ? p_.v_max[0] : p_.v_max[j];
  return std::clamp(p_.gain * ev.input(u_)[j], -v, v);  // speed limit, SPEC 8.6
}

void JointMotor::calc_q(const engine::Eval& ev, engine::VectorRef y) const { y = ev.state(q_); }

void JointMotor::calc_qd(const engine::Eval& ev, engine::VectorRef y) const {
  if (p_.order == 2) {
    y = ev.state(w_);
    return;
  }
  for (Eigen::Index j = 0; j < y.size(); ++j) y[j] = limited(ev, j);
}

void JointMotor::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  const Eigen::Index n = ev.state(q_).size();
  if (p_.order == 1) {
    for (Eigen::Index j = 0; j < n; ++j) xdot[j] = limited(ev, j);  // q' = sat(K u)
    return;
  }
  const auto w = ev.state(w_);
  for (Eigen::Index j = 0; j < n; ++j) {
    xdot[j] = w[j];                                  // q' = w
    xdot[n + j] = (limited(ev, j) - w[j]) / p_.tau;  // tau w' = sat(K u) - w
  }
}

PositionErrorCheck::PositionErrorCheck(std::string id, double tol)
    : Block(std::move(id), "PositionErrorCheck"), tol_(tol) {
  if (!(tol > 0.0) || !std::isfinite(tol))
    throw engine::ParameterError("tol", "expected a tolerance tol > 0 m, got " +
                                            checks::num(tol));
  const auto all = engine::Feedthrough::all();
  p_ref_ = declare_input("p_ref", Shape::vector(3), "m", "planned (computed) position");
  p_ = declare_input("p", Shape::vector(3), "m", "actual position");
  declare_output("e", Shape::vector(3), &PositionErrorCheck::calc_e, all, "m", "p_ref - p");
  declare_output("err", Shape::scalar(), &PositionErrorCheck::calc_err, all, "m", "|e|");
  declare_output("match", Shape::scalar(), &PositionErrorCheck::calc_match, all, "-",
                 "1 while |e| <= tol, else 0");
}

void PositionErrorCheck::calc_e(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.input(p_ref_) - ev.input(p_);
}
void PositionErrorCheck::calc_err(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = (ev.input(p_ref_) - ev.input(p_)).norm();
}
void PositionErrorCheck::calc_match(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = (ev.input(p_ref_) - ev.input(p_)).norm() <= tol_ ? 1.0 : 0.0;
}

}  // namespace blocks::arm

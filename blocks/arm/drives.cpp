#include "blocks/arm/drives.h"

#include <algorithm>
#include <cmath>

#include "blocks/math/checks.h"
#include "engine/model/eval.h"

namespace blocks::arm {

using engine::Shape;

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
  u_ = declare_input("u", n);
  q_out_ = declare_output("q", n, &JointMotor::calc_q, engine::kNoFeedthrough, "rad, m");
  qd_out_ = declare_output("qd", n, &JointMotor::calc_qd,
                           p_.order == 1 ? engine::Feedthrough{u_} : engine::kNoFeedthrough,
                           "rad/s");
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
  p_ref_ = declare_input("p_ref", Shape::vector(3), "m");
  p_ = declare_input("p", Shape::vector(3), "m");
  declare_output("e", Shape::vector(3), &PositionErrorCheck::calc_e, engine::Feedthrough::all(),
                 "m");
  declare_output("err", Shape::scalar(), &PositionErrorCheck::calc_err,
                 engine::Feedthrough::all(), "m");
  declare_output("match", Shape::scalar(), &PositionErrorCheck::calc_match);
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

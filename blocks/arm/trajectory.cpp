#include "blocks/arm/trajectory.h"

#include <cmath>
#include <stdexcept>

#include "blocks/arm/polynomial.h"
#include "blocks/math/checks.h"
#include "engine/model/eval.h"

namespace blocks::arm {

using engine::Shape;

const std::array<const char*, PolyTrajectory::kNumValues> PolyTrajectory::kNames = {
    "q0", "qf", "v0", "vf", "a0", "af", "tf"};

PolyTrajectory::PolyTrajectory(std::string id, Params p)
    : Block(std::move(id), p.kind == Kind::kCubic ? "CubicTrajectory" : "QuinticTrajectory"),
      p_(std::move(p)) {
  checks::finite("t0", p_.t0);
  Eigen::Index n = 1;
  for (int k = 0; k < kNumValues; ++k) {
    if (p_.port[k]) continue;
    const Eigen::VectorXd& v = p_.value[k];
    if (v.size() == 0) throw engine::ParameterError(kNames[k], "expected a scalar or a vector");
    checks::finite(kNames[k], Eigen::MatrixXd(v));
    if (k == kTf) {
      if (v.size() != 1 || !(v[0] > 0.0))
        throw engine::ParameterError("tf", "expected one move time tf > 0 s, got " +
                                               (v.size() == 1 ? checks::num(v[0])
                                                              : std::to_string(v.size()) +
                                                                    " values"));
      continue;
    }
    if (v.size() > 1) {
      if (n > 1 && v.size() != n)
        throw engine::ParameterError(kNames[k], std::string("expected ") + std::to_string(n) +
                                                    " values (like the other boundary vectors) "
                                                    "or a scalar, got " +
                                                    std::to_string(v.size()));
      n = v.size();
    }
  }
  const Shape shape = n > 1 ? Shape::vector(static_cast<int>(n)) : Shape::inherited();
  for (int k = 0; k < kNumValues; ++k)
    if (p_.port[k]) in_[k] = declare_input(kNames[k], k == kTf ? Shape::scalar() : shape);
  q_ = declare_output("q", shape, &PolyTrajectory::calc_q);
  qd_ = declare_output("qd", shape, &PolyTrajectory::calc_qd);
  qdd_ = declare_output("qdd", shape, &PolyTrajectory::calc_qdd);
}

void PolyTrajectory::infer_sizes(engine::SizeContext& ctx) const {
  Shape n = ctx.output(q_);
  for (int k = 0; k < kNumValues && !n.known(); ++k)
    if (p_.port[k] && k != kTf) n = ctx.input(in_[k]);
  if (!n.known() && ctx.final_pass()) n = Shape::scalar();
  if (!n.known()) return;
  if (!n.is_vector()) {
    ctx.fail("boundary inputs must be vectors, got " + n.str());
    return;
  }
  for (auto o : {q_, qd_, qdd_}) ctx.set_output(o, n);
  for (int k = 0; k < kNumValues; ++k)
    if (p_.port[k] && k != kTf) ctx.set_input(in_[k], n);
}

template <class F>
void PolyTrajectory::each(const engine::Eval& ev, engine::VectorRef y, F pick) const {
  auto value = [&](int k, Eigen::Index j) {
    if (p_.port[k]) {
      const auto u = ev.input(in_[k]);
      return u.size() == 1 ? u[0] : u[j];
    }
    const Eigen::VectorXd& v = p_.value[k];
    return v.size() == 1 ? v[0] : v[j];
  };
  const double tf = value(kTf, 0);
  if (!(tf > 0.0))
    throw std::domain_error("move time tf must be > 0 s, got " + checks::num(tf));
  const double tau = ev.t() - p_.t0;
  for (Eigen::Index j = 0; j < y.size(); ++j) {
    Boundary b;
    b.q0 = value(kQ0, j);
    b.qf = value(kQf, j);
    b.v0 = value(kV0, j);
    b.vf = value(kVf, j);
    const bool quintic = p_.kind == Kind::kQuintic;
    if (quintic) {
      b.acc0 = value(kA0, j);
      b.accf = value(kAf, j);
    }
    const Coefficients a = quintic ? quintic_coefficients(b, tf)   // K-14
                                   : cubic_coefficients(b, tf);    // K-13
    y[j] = pick(evaluate(a, tf, tau));
  }
}

void PolyTrajectory::calc_q(const engine::Eval& ev, engine::VectorRef y) const {
  each(ev, y, [](const PolySample& s) { return s.q; });
}
void PolyTrajectory::calc_qd(const engine::Eval& ev, engine::VectorRef y) const {
  each(ev, y, [](const PolySample& s) { return s.qd; });
}
void PolyTrajectory::calc_qdd(const engine::Eval& ev, engine::VectorRef y) const {
  each(ev, y, [](const PolySample& s) { return s.qdd; });
}

}  // namespace blocks::arm

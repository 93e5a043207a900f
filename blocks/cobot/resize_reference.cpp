#include "blocks/cobot/resize_reference.h"

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/model/eval.h"

namespace blocks {

FreeResize::FreeResize(std::string id, const Params& p)
    : Block(std::move(id), "FreeResize"), p_(p) {
  checks::finite("l0", p.l0);
  checks::finite("alpha", p.alpha);
  checks::finite("s0", p.s0);
  checks::finite("dl", p.dl);
  if (!(p.w > 0.0) || !std::isfinite(p.w))
    throw engine::ParameterError(
        "w", "attribute 'w': expected a window length > 0 m, got " + checks::num(p.w));
  s_ = declare_input("s", engine::Shape::scalar(), "m");
  declare_output("E", engine::Shape::vector(2), &FreeResize::calc_E, {s_}, "m, rad");
  declare_output("dE", engine::Shape::vector(2), &FreeResize::calc_dE, {s_}, "-, rad/m");
  declare_output("ddE", engine::Shape::vector(2), &FreeResize::calc_ddE, {s_}, "1/m, rad/m^2");
}

cobot::ResizePoint FreeResize::at(const engine::Eval& ev) const {
  // P-1 (SPEC 5.2); dl = 0 gives l_i = l0 with zero derivatives.
  return cobot::free_resize(ev.input(s_)[0], p_.l0, cobot::FreeResizeWindow{p_.s0, p_.w, p_.dl},
                            p_.alpha, p_.profile);
}

void FreeResize::calc_E(const engine::Eval& ev, engine::VectorRef y) const {
  y = at(ev).E;  // E_i = [l_i, alpha_i], P-1
}

void FreeResize::calc_dE(const engine::Eval& ev, engine::VectorRef y) const {
  y = at(ev).dE;  // E_i' = [l_i', 0], P-1
}

void FreeResize::calc_ddE(const engine::Eval& ev, engine::VectorRef y) const {
  y = at(ev).ddE;  // E_i'' = [l_i'', 0], P-1
}

ConstantSize::ConstantSize(std::string id, double l, double alpha)
    : Block(std::move(id), "ConstantSize"),
      l_(checks::finite("l", l)),
      alpha_(checks::finite("alpha", alpha)) {
  declare_input("s", engine::Shape::scalar(), "m");  // unused: keeps the generator interface
  declare_output("E", engine::Shape::vector(2), &ConstantSize::calc_E, engine::kNoFeedthrough,
                 "m, rad");
  declare_output("dE", engine::Shape::vector(2), &ConstantSize::calc_zero, engine::kNoFeedthrough,
                 "-, rad/m");
  declare_output("ddE", engine::Shape::vector(2), &ConstantSize::calc_zero, engine::kNoFeedthrough,
                 "1/m, rad/m^2");
}

void ConstantSize::calc_E(const engine::Eval&, engine::VectorRef y) const {
  y[0] = l_;  // E_i = [l, alpha]
  y[1] = alpha_;
}

void ConstantSize::calc_zero(const engine::Eval&, engine::VectorRef y) const {
  y.setZero();  // E_i' = E_i'' = 0
}

}  // namespace blocks

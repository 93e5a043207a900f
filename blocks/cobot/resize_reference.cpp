#include "blocks/cobot/resize_reference.h"

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kFreeResizeRegistration{
    {.type = "FreeResize",
     .category = "cobot",
     .summary = "Free-resize reference E_i(s) with analytic derivatives (proposal P-1)",
     .params = {{"l0", "double", "0.2", "m", "base size", "", "finite"},
                {"alpha", "double", "", "rad", "module angle alpha_i", "-pi/6", "finite"},
                {"s0", "double", "0", "m", "start of the resize window", "", "finite"},
                {"w", "double", "1", "m", "window length (> 0)", "", "> 0"},
                {"dl", "double", "0", "m",
                 "peak (bump) or final (smoothstep) size change; 0 = constant size", "", "finite"},
                {"profile", "string", "bump", "-",
                 "bump: 64 x^3 (1-x)^3 (expand and retract) | smoothstep: 6x^5 - 15x^4 + "
                 "10x^3 (monotone)",
                 "", "bump | smoothstep"}},
     .equation = "x = (s - s0)/w; l = l0 + dl b(x), l' = dl b'(x)/w, l'' = dl b''(x)/w^2",
     .reference = "Fig 5.3; SPEC 5.2 proposal P-1",
     .notes = "Stateless; feeds through from s. C^2: l, l', l'' continuous."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      FreeResize::Params q;
      q.l0 = p.get<double>("l0");
      q.alpha = p.require<double>("alpha");
      q.s0 = p.get<double>("s0");
      q.w = p.get<double>("w");
      q.dl = p.get<double>("dl");
      const std::string profile = p.get<std::string>("profile");
      if (profile == "bump") {
        q.profile = cobot::ResizeProfile::kBump;
      } else if (profile == "smoothstep") {
        q.profile = cobot::ResizeProfile::kSmoothstep;
      } else {
        throw engine::ParameterError("profile",
                                     "attribute 'profile': expected 'bump' or "
                                     "'smoothstep', got '" +
                                         profile + "'");
      }
      return std::make_unique<FreeResize>(id, q);
    }};

const engine::BlockRegistration kConstantSizeRegistration{
    {.type = "ConstantSize",
     .category = "cobot",
     .summary = "Constant resize reference E_i = [l, alpha], E_i' = E_i'' = 0",
     .params = {{"l", "double", "0.2", "m", "size l_i", "", "finite"},
                {"alpha", "double", "", "rad", "module angle alpha_i", "pi/2", "finite"}},
     .equation = "E = [l, alpha], dE = ddE = 0",
     .reference = "Fig 5.3; E-5.4.1",
     .notes = "Stateless; no feedthrough (the outputs do not depend on s)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double l = p.get<double>("l");
      return std::make_unique<ConstantSize>(id, l, p.require<double>("alpha"));
    }};

FreeResize::FreeResize(std::string id, const Params& p)
    : Block(std::move(id), "FreeResize"), p_(p) {
  checks::finite("l0", p.l0);
  checks::finite("alpha", p.alpha);
  checks::finite("s0", p.s0);
  checks::finite("dl", p.dl);
  if (!(p.w > 0.0) || !std::isfinite(p.w))
    throw engine::ParameterError(
        "w", "attribute 'w': expected a window length > 0 m, got " + checks::num(p.w));
  s_ = declare_input("s", engine::Shape::scalar(), "m", "arc length");
  declare_output("E", engine::Shape::vector(2), &FreeResize::calc_E, {s_}, "m, rad",
                 "E_i = [l_i, alpha_i]");
  declare_output("dE", engine::Shape::vector(2), &FreeResize::calc_dE, {s_}, "-, rad/m",
                 "E_i' = [l_i', 0]");
  declare_output("ddE", engine::Shape::vector(2), &FreeResize::calc_ddE, {s_}, "1/m, rad/m^2",
                 "E_i'' = [l_i'', 0]");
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
  declare_input("s", engine::Shape::scalar(), "m", "arc length (unused; generator interface)");
  declare_output("E", engine::Shape::vector(2), &ConstantSize::calc_E, engine::kNoFeedthrough,
                 "m, rad", "E_i = [l_i, alpha_i]");
  declare_output("dE", engine::Shape::vector(2), &ConstantSize::calc_zero, engine::kNoFeedthrough,
                 "-, rad/m", "E_i' = [l_i', 0]");
  declare_output("ddE", engine::Shape::vector(2), &ConstantSize::calc_zero, engine::kNoFeedthrough,
                 "1/m, rad/m^2", "E_i'' = [l_i'', 0]");
}

void ConstantSize::calc_E(const engine::Eval&, engine::VectorRef y) const {
  y[0] = l_;  // E_i = [l, alpha]
  y[1] = alpha_;
}

void ConstantSize::calc_zero(const engine::Eval&, engine::VectorRef y) const {
  y.setZero();  // E_i' = E_i'' = 0
}

}  // namespace blocks

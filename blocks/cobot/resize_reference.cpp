#include "blocks/cobot/resize_reference.h"

#include <algorithm>
#include <cmath>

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

const engine::BlockRegistration kUserResizeRegistration{
    {.type = "UserResize",
     .category = "cobot",
     .summary = "User resize reference E_i(s) = [l_i(s), alpha_i(s)]; E_i', E_i'' derived exactly",
     .params = {{"E", "expr", "", "m, rad",
                 "2 comma-separated expressions in s and the diagram parameters: l_i(s), "
                 "alpha_i(s)",
                 "0.2 + 0.05*sin(2*s), -pi/6"},
                {"check_range", "vector", "[0 1]", "m",
                 "s interval of the check of `blocksim check` (gaps and kinks of E)", "",
                 "[from to], from < to"}},
     .equation = "E = [l(s), alpha(s)], dE = dE/ds, ddE = d2E/ds2 (automatic differentiation "
                 "of the expressions, exact to rounding)",
     .reference = "Fig 5.3",
     .notes = "Stateless; feeds through from s. A piecewise E (?:, comparisons, abs, min, max) "
              "has the derivatives of the piece its value takes (one-sided at a joint); "
              "`blocksim check` warns where E jumps (a gap) or E' jumps (a kink) in "
              "check_range."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const std::string E = p.require<std::string>("E");
      const Eigen::VectorXd range = p.get<Eigen::VectorXd>("check_range");
      if (range.size() != 2)
        throw engine::ParameterError(
            "check_range", "attribute 'check_range': expected [from to] (2 values, m), got " +
                               std::to_string(range.size()) + " values");
      return std::make_unique<UserResize>(id, E, range(0), range(1), &p.scope());
    }};

UserResize::UserResize(std::string id, const std::string& E, double check_from, double check_to,
                       const engine::ExpressionScope* params)
    : Block(std::move(id), "UserResize"), check_from_(check_from), check_to_(check_to) {
  checks::finite("check_range", check_from);
  checks::finite("check_range", check_to);
  if (!(check_from < check_to))
    throw engine::ParameterError("check_range",
                                 "attribute 'check_range': expected [from to] with from < to "
                                 "(m), got [" +
                                     checks::num(check_from) + " " + checks::num(check_to) + "]");
  E_ = std::make_unique<cobot::UserCurve>(
      "E", E, 2, "required (two comma-separated expressions in s: l_i, alpha_i)",
      "l_i and alpha_i", params);
  s_ = declare_input("s", engine::Shape::scalar(), "m", "arc length");
  declare_output("E", engine::Shape::vector(2), &UserResize::calc_E, {s_}, "m, rad",
                 "E_i = [l_i, alpha_i]");
  declare_output("dE", engine::Shape::vector(2), &UserResize::calc_dE, {s_}, "-, rad/m",
                 "E_i' = dE_i/ds");
  declare_output("ddE", engine::Shape::vector(2), &UserResize::calc_ddE, {s_}, "1/m, rad/m^2",
                 "E_i'' = d2E_i/ds2");
}

cobot::ResizePoint UserResize::at(double s) const {
  cobot::ResizePoint q;
  E_->eval2(s, q.E.data(), q.dE.data(), q.ddE.data());
  return q;
}

void UserResize::calc_E(const engine::Eval& ev, engine::VectorRef y) const {
  y = at(ev.input(s_)[0]).E;
}

void UserResize::calc_dE(const engine::Eval& ev, engine::VectorRef y) const {
  y = at(ev.input(s_)[0]).dE;
}

void UserResize::calc_ddE(const engine::Eval& ev, engine::VectorRef y) const {
  y = at(ev.input(s_)[0]).ddE;
}

std::vector<std::string> UserResize::check_warnings() const {
  constexpr double kTolGap = 1e-9, kTolKink = 1e-8;  // as WorkspaceReference's user path
  static const char* const kComponent[] = {"1 (l_i)", "2 (alpha_i)"};
  const auto fmt2 = [](const Eigen::VectorXd& v) {
    return "[" + checks::num(v(0)) + ", " + checks::num(v(1)) + "]";
  };
  std::vector<std::string> out;
  for (const auto& j : E_->joints(check_from_, check_to_, 1001)) {
    for (int c = 0; c < 2; ++c) {
      const double gap = std::abs(j.f_right(c) - j.f_left(c)) /
                         std::max(1.0, j.f_left.cwiseAbs().maxCoeff());
      const double kink = std::abs(j.d_right(c) - j.d_left(c)) /
                          std::max(1.0, j.d_left.cwiseAbs().maxCoeff());
      if (!(gap <= kTolGap)) {
        out.push_back("user resize reference: E has a gap at s = " + checks::num(j.s_right) +
                      " m: E jumps from " + fmt2(j.f_left) + " to " + fmt2(j.f_right) +
                      " (component " + kComponent[c] + ")");
        break;
      }
      if (!(kink <= kTolKink)) {
        out.push_back("user resize reference: E has a kink at s = " + checks::num(j.s_right) +
                      " m: E' jumps from " + fmt2(j.d_left) + " to " + fmt2(j.d_right) +
                      " (component " + kComponent[c] + ")");
        break;
      }
    }
  }
  return out;
}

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

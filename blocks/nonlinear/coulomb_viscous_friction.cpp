// CoulombViscousFriction: y = sign(u) · (gain · |u| + offset), element-wise, y(0) = 0
// (Simulink's Coulomb and Viscous Friction).
//
// Written y = gain · u + s · offset with the sign s (−1, 0, +1) in memory "sign", switched
// at major steps only; the zero crossing "u" locates the jump of s · offset at u = 0 (a
// located crossing decides the new sign even when u is a rounding error short of 0). Where
// u was exactly 0 at the last major step (s = 0) the output takes the sign of u as it is, so
// the step that leaves 0 is on the right branch at once and y = 0 at u = 0 itself.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "blocks/math/checks.h"
#include "blocks/nonlinear/edge.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

class CoulombViscousFriction final : public engine::Block {
 public:
  CoulombViscousFriction(std::string id, double offset, double gain)
      : Block(std::move(id), "CoulombViscousFriction"),
        offset_(checks::finite("offset", offset)),
        gain_(checks::finite("gain", gain)) {
    in_ = declare_input("in", engine::Shape::inherited(), "", "u (e.g. a velocity)");
    declare_output("out", engine::Shape::inherited(), &CoulombViscousFriction::calc_y, {in_}, "",
                   "y = sign(u) (gain |u| + offset)", "as in");
    sign_ = declare_mode("sign", engine::SizeRule::like(in_), 0.0);
    zero_zc_ = declare_zero_crossing("u", engine::SizeRule::like(in_));
  }

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override {
    g = ev.input(in_);
  }

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override {
    const auto u = ev.input(in_);
    auto sign = m.memory(sign_);
    bool changed = false;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double next =
          side_of_zero(u[i], ev.zero_crossing_fired(zero_zc_, static_cast<int>(i)));
      if (next != sign[i]) {
        sign[i] = next;
        changed = true;
      }
    }
    return changed;
  }

  /// Slope gain (the Coulomb term is constant on each side of 0).
  bool output_jacobian(engine::OutputPort, const engine::Eval& ev,
                       engine::JacobianSink& J) const override {
    if (gain_ != 0.0)
      for (int i = 0; i < ev.input_size(in_); ++i) J.input(i, in_, i, gain_);
    return true;
  }

  /// An input at 0, where the output jumps by 2 offset: the side the sign memory takes.
  std::string nondifferentiable(const engine::Eval& ev) const override {
    const auto u = ev.input(in_);
    const auto sign = ev.memory(sign_);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      if (u[i] != 0.0 || offset_ == 0.0)
        continue;
      const double s = sign[i];
      return (u.size() == 1 ? std::string("input") : "input element " + std::to_string(i + 1)) +
             " at 0, where the Coulomb friction jumps: " +
             (s > 0   ? "the positive side (+offset)"
              : s < 0 ? "the negative side (-offset)"
                      : "the value 0 (no offset)") +
             " and slope gain are taken";
    }
    return "";
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const auto u = ev.input(in_);
    const auto sign = ev.memory(sign_);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double s = sign[i] != 0.0 ? sign[i] : (u[i] > 0.0) - (u[i] < 0.0);
      y[i] = gain_ * u[i] + s * offset_;
    }
  }

  double offset_, gain_;
  engine::InputPort in_;
  engine::ModeSlot sign_;
  engine::ZeroCrossingSlot zero_zc_;
};

const engine::BlockRegistration kCoulombViscousFrictionRegistration{
    {.type = "CoulombViscousFriction",
     .category = "nonlinear",
     .summary = "Coulomb (offset) plus viscous (gain) friction, a jump at u = 0",
     .ports = {},
     .params = {{"offset", "double", "1", "-", "Coulomb friction: the jump from 0 at u = 0+", "",
                 "finite"},
                {"gain", "double", "1", "-", "viscous friction coefficient (slope)", "",
                 "finite"}},
     .equation = "y = sign(u) * (gain * |u| + offset), y = 0 at u = 0",
     .reference = "",
     .notes = "No states and no sample time of its own (evaluated wherever its input is). Memory 'sign' (-1, 0, +1) switched at major steps only; zero crossing u locates "
              "the jump. y = 0 where u is exactly 0; a step that starts at u = 0 takes the sign "
              "of u; a located crossing switches straight to the new side. Scalar offset and gain apply to every "
              "element (Simulink's defaults are offset [1 3 2 0], gain 1, and a vector offset "
              "there widens a scalar input). Feeds through."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double offset = p.get<double>("offset");
      const double gain = p.get<double>("gain");
      return std::make_unique<CoulombViscousFriction>(id, offset, gain);
    }};

}  // namespace blocks

// Backlash: a system with play of total width `width`, centred on the output, element-wise
// (Simulink's Backlash). Against the output y_p at the last major step,
//
//   y = min(max(y_p, u − width/2), u + width/2)
//
// Memory "region" per element (+1 engaged pushing up: y = u − width/2; −1 engaged pushing
// down: y = u + width/2; 0 disengaged: y = y_p held) and "y_p" (initially `initial`); zero
// crossings "engage up" (u − width/2 − y_p) and "engage down" (u + width/2 − y_p) locate the
// engagement edges. While engaged, y_p moves with the output at every major step (the output
// at that instant is unchanged: no solver restart); the input turning back is the crossing
// of the same edge in the other direction, where the output is held.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

class Backlash final : public engine::Block {
 public:
  Backlash(std::string id, double width, double initial)
      : Block(std::move(id), "Backlash"),
        half_(0.5 * checks::finite("width", width)),
        initial_(checks::finite("initial", initial)) {
    if (!(width >= 0.0))
      throw engine::ParameterError("width", "expected a width >= 0, got " + checks::num(width));
    in_ = declare_input("in", engine::Shape::inherited(), "", "u");
    declare_output("out", engine::Shape::inherited(), &Backlash::calc_y, {in_}, "",
                   "y: held inside the play, u -+ width/2 while engaged", "as in");
    region_ = declare_mode("region", engine::SizeRule::like(in_), 0.0);
    held_ = declare_mode("y_p", engine::SizeRule::like(in_), initial_);
    up_zc_ = declare_zero_crossing("engage up", engine::SizeRule::like(in_));
    down_zc_ = declare_zero_crossing("engage down", engine::SizeRule::like(in_));
  }

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override {
    const auto u = ev.input(in_);
    const auto held = ev.memory(held_);
    const Eigen::Index n = u.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      g[i] = u[i] - half_ - held[i];
      g[n + i] = u[i] + half_ - held[i];
    }
  }

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override {
    const auto u = ev.input(in_);
    auto region = m.memory(region_);
    auto held = m.memory(held_);
    bool changed = false;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const int j = static_cast<int>(i);
      const int f_up = ev.zero_crossing_fired(up_zc_, j);
      const int f_dn = ev.zero_crossing_fired(down_zc_, j);
      const double a = u[i] - half_ - held[i];  // > 0: pushing the upper side
      const double b = u[i] + half_ - held[i];  // < 0: pushing the lower side
      double next;
      if (f_up > 0)
        next = 1.0;  // reached the upper side (even a rounding error short)
      else if (f_dn < 0)
        next = -1.0;
      else if (f_up < 0 || f_dn > 0)
        next = 0.0;  // turned back through the side it pushed: disengaged, held
      else if (a > 0.0 || (a == 0.0 && region[i] > 0.0))
        next = 1.0;
      else if (b < 0.0 || (b == 0.0 && region[i] < 0.0))
        next = -1.0;
      else
        next = 0.0;
      if (next > 0.0)
        held[i] = u[i] - half_;  // the output at t; bookkeeping while the region holds
      else if (next < 0.0)
        held[i] = u[i] + half_;
      if (next != region[i]) {
        region[i] = next;
        changed = true;
      }
    }
    return changed;
  }

  /// Slope 1 while engaged (region memory +1 or -1), 0 while the output is held in the play.
  bool output_jacobian(engine::OutputPort, const engine::Eval& ev,
                       engine::JacobianSink& J) const override {
    const auto region = ev.memory(region_);
    for (Eigen::Index i = 0; i < region.size(); ++i)
      if (region[i] != 0.0)
        J.input(static_cast<int>(i), in_, static_cast<int>(i), 1.0);
    return true;
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const auto u = ev.input(in_);
    const auto region = ev.memory(region_);
    const auto held = ev.memory(held_);
    for (Eigen::Index i = 0; i < u.size(); ++i)
      y[i] = region[i] > 0.0 ? u[i] - half_ : region[i] < 0.0 ? u[i] + half_ : held[i];
  }

  double half_, initial_;
  engine::InputPort in_;
  engine::ModeSlot region_, held_;
  engine::ZeroCrossingSlot up_zc_, down_zc_;
};

const engine::BlockRegistration kBacklashRegistration{
    {.type = "Backlash",
     .category = "nonlinear",
     .summary = "Play of total width `width` between input and output",
     .ports = {},
     .params = {{"width", "double", "1", "-", "whole dead band (play) width, >= 0", "", ">= 0"},
                {"initial", "double", "0", "-", "initial output: the centre of the play at t0",
                 "", "finite"}},
     .equation = "y = u - width/2 while u pushes up, u + width/2 while it pushes down, else y "
                 "held; i.e. y = min(max(y_p, u - width/2), u + width/2)",
     .reference = "",
     .notes = "No states and no sample time of its own (evaluated wherever its input is). Simulink's Backlash (zero-crossing detection on): modes disengaged, engaged "
              "positive and negative in memory 'region', the held output in 'y_p'; zero "
              "crossings u -+ width/2 - y_p locate engagement. At t0 an input outside the play "
              "engages at once (initial 5, width 2, u = 7: y = 6). The output is held from the "
              "last major step before the input turns back, so a smooth extremum inside a step "
              "is missed by at most |u''| h^2/8 (h the step): max_step bounds it. Width 0: y = u. "
              "Scalar width and initial apply to every element (Simulink also takes vectors). "
              "Feeds through."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double width = p.get<double>("width");
      const double initial = p.get<double>("initial");
      return std::make_unique<Backlash>(id, width, initial);
    }};

}  // namespace blocks

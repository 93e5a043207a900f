// Relay: on/off with hysteresis, element-wise. Switches on when u >= on_threshold, off when
// u <= off_threshold (off_threshold <= on_threshold), holds its state in between.
//
//   y = on_value (state on)      y = off_value (state off)
//
// Memory "on" per element (1 or 0) is switched at major steps only: by a located crossing of
// "on" (u − on_threshold, rising) or "off" (u − off_threshold, falling), even when u is a
// rounding error short of the threshold, else from u. The output reads the memory alone.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

class Relay final : public engine::Block {
 public:
  Relay(std::string id, double on_threshold, double off_threshold, double on_value,
        double off_value, bool initially_on)
      : Block(std::move(id), "Relay"),
        on_threshold_(checks::finite("on_threshold", on_threshold)),
        off_threshold_(checks::finite("off_threshold", off_threshold)),
        on_value_(checks::finite("on_value", on_value)),
        off_value_(checks::finite("off_value", off_value)) {
    if (off_threshold_ > on_threshold_)
      throw engine::ParameterError(
          "off_threshold", "expected off_threshold <= on_threshold, got off_threshold = " +
                               checks::num(off_threshold_) +
                               " > on_threshold = " + checks::num(on_threshold_));
    in_ = declare_input("in", engine::Shape::inherited(), "", "u");
    declare_output("out", engine::Shape::inherited(), &Relay::calc_y, engine::kNoFeedthrough,
                   "", "on_value while on, off_value while off", "as in");
    on_ = declare_mode("on", engine::SizeRule::like(in_), initially_on ? 1.0 : 0.0);
    on_zc_ = declare_zero_crossing("u - on_threshold", engine::SizeRule::like(in_));
    off_zc_ = declare_zero_crossing("u - off_threshold", engine::SizeRule::like(in_));
  }

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override {
    const auto u = ev.input(in_);
    const Eigen::Index n = u.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      g[i] = u[i] - on_threshold_;
      g[n + i] = u[i] - off_threshold_;
    }
  }

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override {
    const auto u = ev.input(in_);
    auto on = m.memory(on_);
    bool changed = false;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const int j = static_cast<int>(i);
      double next = on[i];
      if (ev.zero_crossing_fired(on_zc_, j) > 0)
        next = 1.0;
      else if (ev.zero_crossing_fired(off_zc_, j) < 0)
        next = 0.0;
      else if (u[i] >= on_threshold_)
        next = 1.0;
      else if (u[i] <= off_threshold_)
        next = 0.0;
      if (next != on[i]) {
        on[i] = next;
        changed = true;
      }
    }
    return changed;
  }

  /// The output reads the memory alone: slope 0 everywhere (nothing to write).
  bool output_jacobian(engine::OutputPort, const engine::Eval&,
                       engine::JacobianSink&) const override {
    return true;
  }

  /// An input at a threshold: the relay's state there, which the linearization keeps.
  std::string nondifferentiable(const engine::Eval& ev) const override {
    const auto u = ev.input(in_);
    const auto on = ev.memory(on_);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const bool at_on = u[i] == on_threshold_, at_off = u[i] == off_threshold_;
      if (!at_on && !at_off)
        continue;
      const std::string what = u.size() == 1 ? "input" : "input element " + std::to_string(i + 1);
      const std::string where = at_on && at_off
                                    ? "the switching threshold " + checks::num(on_threshold_)
                                : at_on ? "the on threshold " + checks::num(on_threshold_)
                                        : "the off threshold " + checks::num(off_threshold_);
      return what + " at " + where + ": the relay stays " + (on[i] != 0.0 ? "on" : "off") +
             " (output " + checks::num(on[i] != 0.0 ? on_value_ : off_value_) + ", slope 0)";
    }
    return "";
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const auto on = ev.memory(on_);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = on[i] != 0.0 ? on_value_ : off_value_;
  }

  double on_threshold_, off_threshold_, on_value_, off_value_;
  engine::InputPort in_;
  engine::ModeSlot on_;
  engine::ZeroCrossingSlot on_zc_, off_zc_;
};

namespace relay {

bool parse_initial(const std::string& text) {
  if (text == "on")
    return true;
  if (text == "off")
    return false;
  throw engine::ParameterError("initial", "expected 'on' or 'off', got '" + text + "'");
}

}  // namespace relay

const engine::BlockRegistration kRelayRegistration{
    {.type = "Relay",
     .category = "nonlinear",
     .summary = "On/off switch with hysteresis between two output values",
     .ports = {},
     .params = {{"on_threshold", "double", "0", "-", "switch on when u >= on_threshold", "",
                 "finite"},
                {"off_threshold", "double", "0", "-",
                 "switch off when u <= off_threshold, <= on_threshold", "",
                 "finite, <= on_threshold"},
                {"on_value", "double", "1", "-", "output while on", "", "finite"},
                {"off_value", "double", "0", "-", "output while off", "", "finite"},
                {"initial", "string", "off", "-",
                 "on | off: the state at t0 when off_threshold < u(t0) < on_threshold", "",
                 "on | off"}},
     .equation = "on when u >= on_threshold, off when u <= off_threshold, else unchanged; "
                 "y = on_value while on, off_value while off",
     .reference = "",
     .notes = "No states and no sample time of its own (evaluated wherever its input is). Memory 'on' (per element) switched at major steps only; zero crossings "
              "u - on_threshold and u - off_threshold locate the switches. At t0 the state "
              "follows u, and 'initial' only when u(t0) lies between the thresholds (Simulink: "
              "off there; 'initial' defaults to off). With equal thresholds u = threshold "
              "is on. Simulink's thresholds default to eps, here 0: u(t0) = 0 exactly is on. "
              "No feedthrough: the output reads the state alone (Simulink's Relay feeds "
              "through), so a relay in a feedback loop is no algebraic loop."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double on_threshold = p.get<double>("on_threshold");
      const double off_threshold = p.get<double>("off_threshold");
      const double on_value = p.get<double>("on_value");
      const double off_value = p.get<double>("off_value");
      const bool initially_on = relay::parse_initial(p.get<std::string>("initial"));
      return std::make_unique<Relay>(id, on_threshold, off_threshold, on_value, off_value,
                                     initially_on);
    }};

}  // namespace blocks

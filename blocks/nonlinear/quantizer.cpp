// Quantizer: y = interval · round(u / interval), element-wise, round half away from zero
// (MATLAB's round, as Simulink's Quantizer).
//
// Memory "level" per element (the integer k of y = k · interval) is switched at major steps
// only; zero crossings "up" (u − (k + 1/2) interval) and "down" (u − (k − 1/2) interval)
// locate the next jump either way. A located crossing moves k by one even when u is a
// rounding error short of the half-interval; otherwise k = round(u / interval). Memory
// "u_seen" keeps the input of the last update: another pass with the same input (the same
// major step, or an input that has not moved) keeps k, so moving k never undoes itself. The
// output reads the memory alone.

#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

class Quantizer final : public engine::Block {
 public:
  Quantizer(std::string id, double interval)
      : Block(std::move(id), "Quantizer"), q_(checks::finite("interval", interval)) {
    if (!(q_ > 0.0))
      throw engine::ParameterError("interval",
                                   "expected a quantization interval > 0, got " + checks::num(q_));
    in_ = declare_input("in", engine::Shape::inherited(), "", "u");
    declare_output("out", engine::Shape::inherited(), &Quantizer::calc_y, engine::kNoFeedthrough,
                   "", "y = interval * round(u / interval)", "as in");
    level_ = declare_mode("level", engine::SizeRule::like(in_), 0.0);
    u_seen_ = declare_mode("u_seen", engine::SizeRule::like(in_), 0.0);
    up_zc_ = declare_zero_crossing("up", engine::SizeRule::like(in_));
    down_zc_ = declare_zero_crossing("down", engine::SizeRule::like(in_));
  }

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override {
    const auto u = ev.input(in_);
    const auto k = ev.memory(level_);
    const Eigen::Index n = u.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      g[i] = u[i] - (k[i] + 0.5) * q_;
      g[n + i] = u[i] - (k[i] - 0.5) * q_;
    }
  }

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override {
    const auto u = ev.input(in_);
    auto k = m.memory(level_);
    auto u_seen = m.memory(u_seen_);
    bool changed = false;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const int j = static_cast<int>(i);
      if (u[i] == u_seen[i])
        continue;  // nothing new (k starts at 0 = round(0 / q) with u_seen = 0)
      u_seen[i] = u[i];  // bookkeeping
      double next = std::round(u[i] / q_);  // half away from zero
      if (ev.zero_crossing_fired(up_zc_, j) > 0 && next <= k[i])
        next = k[i] + 1.0;  // crossed the half-interval above, a rounding error short
      else if (ev.zero_crossing_fired(down_zc_, j) < 0 && next >= k[i])
        next = k[i] - 1.0;
      if (next != k[i]) {
        k[i] = next;
        changed = true;
      }
    }
    return changed;
  }

 public:
  /// The output reads memory alone (the held multiple of q): slope 0, nothing to write.
  bool output_jacobian(engine::OutputPort, const engine::Eval&,
                       engine::JacobianSink&) const override {
    return true;
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const auto k = ev.memory(level_);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = k[i] * q_;
  }

  double q_;
  engine::InputPort in_;
  engine::ModeSlot level_, u_seen_;
  engine::ZeroCrossingSlot up_zc_, down_zc_;
};

const engine::BlockRegistration kQuantizerRegistration{
    {.type = "Quantizer",
     .category = "nonlinear",
     .summary = "Round the input to a multiple of the quantization interval",
     .ports = {},
     .params = {{"interval", "double", "0.5", "-", "quantization interval q, > 0", "", "> 0"}},
     .equation = "y = q * round(u / q), round half away from zero",
     .reference = "",
     .notes = "No states and no sample time of its own (evaluated wherever its input is). Simulink's Quantizer (round-to-nearest, ties away from zero). Memory 'level' "
              "k (y = k q) switched at major steps only, and the input it was decided from; zero crossings u - (k +- 1/2) q locate "
              "the jumps (Simulink's block has none), so a stair step is exact. At a located "
              "crossing the level changes at the half-interval itself, whichever way the input "
              "crosses it; the tie rule applies where no crossing is located. No feedthrough: "
              "the output reads the level alone (Simulink's feeds through)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Quantizer>(id, p.get<double>("interval"));
    }};

}  // namespace blocks

// DeadZone: zero output inside [lower, upper], the input shifted by the nearer edge outside,
// element-wise.
//
//   y = u − lower  (region −1, u < lower)   y = 0  (region 0)   y = u − upper  (region +1)
//
// Memory "region" per element (−1, 0, +1, initially 0) selects the branch; zero crossings
// "lower" (u − lower) and "upper" (u − upper) locate the edges, where the slope of y changes.
// The region changes only at major steps (from a located crossing, else from u), as
// Saturation's, so within a solver step the output is one smooth branch.

#include <algorithm>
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

class DeadZone final : public engine::Block {
 public:
  DeadZone(std::string id, Eigen::VectorXd lower, Eigen::VectorXd upper)
      : Block(std::move(id), "DeadZone"), lower_(std::move(lower)), upper_(std::move(upper)) {
    if (lower_.size() == 0)
      throw engine::ParameterError("lower", "expected a scalar or a vector");
    if (upper_.size() == 0)
      throw engine::ParameterError("upper", "expected a scalar or a vector");
    checks::finite("lower", Eigen::MatrixXd(lower_));
    checks::finite("upper", Eigen::MatrixXd(upper_));
    if (lower_.size() != 1 && upper_.size() != 1 && lower_.size() != upper_.size())
      throw engine::ParameterError("upper", "expected as many elements as lower (" +
                                                std::to_string(lower_.size()) + "), got " +
                                                std::to_string(upper_.size()));
    for (Eigen::Index i = 0; i < width(); ++i)
      if (lo(i) > hi(i))
        throw engine::ParameterError("lower", "expected lower <= upper, got lower = " +
                                                  checks::num(lo(i)) +
                                                  " > upper = " + checks::num(hi(i)));
    in_ = declare_input("in", engine::Shape::inherited(), "", "u");
    out_ = declare_output("out", engine::Shape::inherited(), &DeadZone::calc_y, {in_}, "",
                          "y: 0 inside [lower, upper], u - upper above, u - lower below",
                          "as in");
    region_ = declare_mode("region", engine::SizeRule::like(in_), 0.0);
    lower_zc_ = declare_zero_crossing("lower", engine::SizeRule::like(in_));
    upper_zc_ = declare_zero_crossing("upper", engine::SizeRule::like(in_));
  }

  void infer_sizes(engine::SizeContext& ctx) const override {
    const engine::Shape u = ctx.input(in_);
    if (!u.known())
      return;
    ctx.set_output(out_, u);
    if (width() > 1 && u.size() != width())
      ctx.fail("lower/upper have " + std::to_string(width()) + " elements but input 'in' has " +
               std::to_string(u.size()));
  }

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override {
    const auto u = ev.input(in_);
    const Eigen::Index n = u.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      g[i] = u[i] - lo(i);
      g[n + i] = u[i] - hi(i);
    }
  }

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override {
    const auto u = ev.input(in_);
    auto region = m.memory(region_);
    bool changed = false;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const int j = static_cast<int>(i);
      const int f_lo = ev.zero_crossing_fired(lower_zc_, j);
      const int f_hi = ev.zero_crossing_fired(upper_zc_, j);
      const double next = band_region(f_lo, f_hi, u[i], lo(i), hi(i));
      if (next != region[i]) {
        region[i] = next;
        changed = true;
      }
    }
    return changed;
  }

  /// Slope 1 outside the dead band, 0 inside (by the region memory, as calc_y).
  bool output_jacobian(engine::OutputPort, const engine::Eval& ev,
                       engine::JacobianSink& J) const override {
    const auto region = ev.memory(region_);
    for (Eigen::Index i = 0; i < region.size(); ++i)
      if (region[i] != 0.0)
        J.input(static_cast<int>(i), in_, static_cast<int>(i), 1.0);
    return true;
  }

  /// An input exactly on an edge of the band: the side the region memory takes.
  std::string nondifferentiable(const engine::Eval& ev) const override {
    const auto u = ev.input(in_);
    const auto region = ev.memory(region_);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const bool at_lo = u[i] == lo(i), at_hi = u[i] == hi(i);
      if (!at_lo && !at_hi)
        continue;
      return (u.size() == 1 ? std::string("input") : "input element " + std::to_string(i + 1)) +
             " at the " +
             (at_hi ? "upper edge " + checks::num(hi(i)) : "lower edge " + checks::num(lo(i))) +
             " of the dead zone: " +
             (region[i] == 0.0 ? "the inside (slope 0)" : "the outside (slope 1)") + " is taken";
    }
    return "";
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const auto u = ev.input(in_);
    const auto region = ev.memory(region_);
    for (Eigen::Index i = 0; i < u.size(); ++i)
      y[i] = region[i] > 0.0 ? u[i] - hi(i) : region[i] < 0.0 ? u[i] - lo(i) : 0.0;
  }
  Eigen::Index width() const { return std::max(lower_.size(), upper_.size()); }
  double lo(Eigen::Index i) const { return lower_[lower_.size() == 1 ? 0 : i]; }
  double hi(Eigen::Index i) const { return upper_[upper_.size() == 1 ? 0 : i]; }

  Eigen::VectorXd lower_, upper_;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::ModeSlot region_;
  engine::ZeroCrossingSlot lower_zc_, upper_zc_;
};

const engine::BlockRegistration kDeadZoneRegistration{
    {.type = "DeadZone",
     .category = "nonlinear",
     .summary = "Zero output inside [lower, upper], the input shifted by the edge outside",
     .ports = {},
     .params = {{"lower", "vector", "-0.5", "-", "start of the dead zone (scalar or per element)",
                 "", "finite"},
                {"upper", "vector", "0.5", "-", "end of the dead zone, >= lower", "",
                 "finite, >= lower"}},
     .equation = "y = u - upper for u > upper; 0 for lower <= u <= upper; u - lower for u < lower",
     .reference = "",
     .notes = "No states and no sample time of its own (evaluated wherever its input is). Memory 'region' (-1, 0, +1 per element) switched at major "
              "steps only; zero crossings u - lower and u - upper locate the edges, where the "
              "slope changes. Feeds through. As Simulink's Dead Zone with zero-crossing "
              "detection on (its defaults -0.5 and 0.5 too)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd lower = p.get<Eigen::VectorXd>("lower");
      Eigen::VectorXd upper = p.get<Eigen::VectorXd>("upper");
      return std::make_unique<DeadZone>(id, std::move(lower), std::move(upper));
    }};

}  // namespace blocks

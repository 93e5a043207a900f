// DcMotorSpeed: the speed of a DC motor whose electrical time constant is negligible, a
// first-order lag from armature voltage to shaft speed, tau w' = K u - w, with one continuous
// state. A block of the plugin examples/plugin (docs/adding-a-block.md, "As a plugin").

#include <cmath>
#include <memory>
#include <string>

#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace roboblocks {

class DcMotorSpeed final : public engine::Block {
 public:
  DcMotorSpeed(std::string id, double k, double tau, double w0)
      : Block(std::move(id), "DcMotorSpeed"), k_(k), tau_(tau) {
    if (!std::isfinite(k_))
      throw engine::ParameterError("K", "expected a finite speed constant, got " +
                                            engine::format_double(k_));
    if (!(tau_ > 0.0) || !std::isfinite(tau_))
      throw engine::ParameterError("tau", "expected a finite time constant > 0 s, got " +
                                              engine::format_double(tau_));
    if (!std::isfinite(w0))
      throw engine::ParameterError("w0", "expected a finite initial speed, got " +
                                             engine::format_double(w0));
    in_ = declare_input("u", engine::Shape::scalar(), "V", "armature voltage u");
    declare_output("w", engine::Shape::scalar(), &DcMotorSpeed::calc_w, engine::kNoFeedthrough,
                   "rad/s", "shaft speed w");
    x_ = declare_state("w", Eigen::VectorXd::Constant(1, w0));
  }

  void calc_derivatives(const engine::Eval& ev, engine::VectorRef wdot) const override {
    wdot[0] = (k_ * ev.input(in_)[0] - ev.state(x_)[0]) / tau_;  // tau w' = K u - w
  }

 private:
  void calc_w(const engine::Eval& ev, engine::VectorRef w) const { w = ev.state(x_); }

  double k_, tau_;
  engine::InputPort in_;
  engine::StateSlot x_;
};

const engine::BlockRegistration kDcMotorSpeedRegistration{
    {.type = "DcMotorSpeed",
     .category = "robotics",
     .summary = "DC motor speed from armature voltage: a first-order lag",
     .params = {{"K", "double", "1", "rad/(V s)", "steady-state speed per volt", "", "finite"},
                {"tau", "double", "", "s", "mechanical time constant J R / (R b + k_t k_e)",
                 "0.05", "> 0"},
                {"w0", "double", "0", "rad/s", "initial speed", "", "finite"}},
     .equation = "tau w' = K u - w;  for a constant u = U from w(0) = w0:\n"
                 "w(t) = K U + (w0 - K U) exp(-t / tau)",
     .reference = "",
     .notes = "State 'w' (continuous). No feedthrough: w is the state. The armature "
              "inductance is neglected (electrical time constant << tau)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<DcMotorSpeed>(id, p.get<double>("K"), p.require<double>("tau"),
                                            p.get<double>("w0"));
    }};

}  // namespace roboblocks

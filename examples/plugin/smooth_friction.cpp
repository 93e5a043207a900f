// SmoothFriction: a stateless friction law of a joint, Coulomb friction smoothed by tanh plus
// viscous friction, F = Fc tanh(v / v_s) + b v. A block of the plugin examples/plugin: the
// same file and declaration as a built-in block (docs/adding-a-block.md), built with
// blocksim_add_block_library.

#include <cmath>
#include <memory>
#include <string>

#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace roboblocks {

class SmoothFriction final : public engine::Block {
 public:
  SmoothFriction(std::string id, double fc, double b, double vs)
      : Block(std::move(id), "SmoothFriction"), fc_(fc), b_(b), vs_(vs) {
    if (!(fc_ >= 0.0) || !std::isfinite(fc_))
      throw engine::ParameterError("Fc", "expected a finite Coulomb force >= 0 N, got " +
                                             engine::format_double(fc_));
    if (!(b_ >= 0.0) || !std::isfinite(b_))
      throw engine::ParameterError("b", "expected a finite viscous coefficient >= 0 N s/m, got " +
                                            engine::format_double(b_));
    if (!(vs_ > 0.0) || !std::isfinite(vs_))
      throw engine::ParameterError("v_s", "expected a finite smoothing speed > 0 m/s, got " +
                                              engine::format_double(vs_));
    in_ = declare_input("v", engine::Shape::inherited(), "m/s", "sliding speed v");
    declare_output("F", engine::Shape::inherited(), &SmoothFriction::calc_f, {in_}, "N",
                   "friction force F, opposing motion when fed back with a minus sign", "as v");
  }

 private:
  void calc_f(const engine::Eval& ev, engine::VectorRef f) const {
    const auto v = ev.input(in_);
    for (Eigen::Index k = 0; k < v.size(); ++k) f[k] = fc_ * std::tanh(v[k] / vs_) + b_ * v[k];
  }

  double fc_, b_, vs_;
  engine::InputPort in_;
};

const engine::BlockRegistration kSmoothFrictionRegistration{
    {.type = "SmoothFriction",
     .category = "robotics",
     .summary = "Coulomb friction smoothed by tanh, plus viscous friction",
     .params = {{"Fc", "double", "1", "N", "Coulomb friction force (the level at |v| >> v_s)", "",
                 ">= 0"},
                {"b", "double", "0", "N s/m", "viscous friction coefficient", "", ">= 0"},
                {"v_s", "double", "0.01", "m/s",
                 "smoothing speed: F reaches 76 % of Fc at v = v_s", "", "> 0"}},
     .equation = "F[k] = Fc tanh(v[k] / v_s) + b v[k]",
     .reference = "",
     .notes = "Stateless; F feeds through from v (element-wise, any size). Odd in v and "
              "smooth, so an implicit solver sees a finite slope Fc / v_s + b at v = 0 where "
              "the discontinuous Coulomb law has none."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<SmoothFriction>(id, p.get<double>("Fc"), p.get<double>("b"),
                                              p.get<double>("v_s"));
    }};

}  // namespace roboblocks

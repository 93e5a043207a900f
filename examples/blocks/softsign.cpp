// Softsign: a smooth saturation, y = u / (1 + |u| / scale), element-wise.
// The whole block: its class, its ports and its declaration, in one file.

#include <cmath>
#include <memory>
#include <string>

#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

class Softsign final : public engine::Block {
 public:
  Softsign(std::string id, double scale) : Block(std::move(id), "Softsign"), scale_(scale) {
    if (!(scale_ > 0.0) || !std::isfinite(scale_))
      throw engine::ParameterError("scale", "expected a finite number > 0, got " +
                                                engine::format_double(scale_));
    in_ = declare_input("in", engine::Shape::inherited(), "-", "u");
    declare_output("out", engine::Shape::inherited(), &Softsign::calc_y, {in_}, "-",
                   "y, |y| < scale", "as in");
  }

  // Optional: the exact slope, for linearization (without it, linearize differentiates the
  // block numerically). dy[k]/du[k] = 1 / (1 + |u[k]| / scale)^2, the same on both sides of 0.
  bool output_jacobian(engine::OutputPort, const engine::Eval& ev,
                       engine::JacobianSink& J) const override {
    const auto u = ev.input(in_);
    for (Eigen::Index k = 0; k < u.size(); ++k) {
      const double d = 1.0 + std::abs(u[k]) / scale_;
      J.input(static_cast<int>(k), in_, static_cast<int>(k), 1.0 / (d * d));
    }
    return true;
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    const auto u = ev.input(in_);
    for (Eigen::Index k = 0; k < u.size(); ++k) y[k] = u[k] / (1.0 + std::abs(u[k]) / scale_);
  }

  double scale_;
  engine::InputPort in_;
};

const engine::BlockRegistration kSoftsignRegistration{
    {.type = "Softsign",
     .category = "nonlinear",
     .summary = "Smooth saturation towards +-scale",
     .params = {{"scale", "double", "1", "-", "the limit |y| approaches", "", "> 0"}},
     .equation = "y[k] = u[k] / (1 + |u[k]| / scale)",
     .reference = "",
     .notes = "Stateless; out feeds through from in. Slope 1 at u = 0."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Softsign>(id, p.get<double>("scale"));
    }};

}  // namespace blocks

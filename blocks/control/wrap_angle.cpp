#include "blocks/control/wrap_angle.h"

#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kWrapAngleRegistration{
    {.type = "WrapAngle",
     .category = "control",
     .summary = "Angle wrapped into (-pi, pi], element-wise",
     .ports = {},
     .params = {},
     .equation = "y = x - 2 pi round(x / 2 pi), with -pi mapped to +pi",
     .reference = "SPEC 0.3 (wrap), Fig 7.5 angle correction (SPEC 4.13, S-77)",
     .notes = "Stateless; out feeds through from in."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WrapAngle>(id);
    }};

WrapAngle::WrapAngle(std::string id) : Block(std::move(id), "WrapAngle") {
  in_ = declare_input("in", engine::Shape::inherited(), "rad", "x");
  declare_output("out", engine::Shape::inherited(), &WrapAngle::calc_y, {in_}, "rad", "wrap(x)",
                 "as in");
}

void WrapAngle::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto x = ev.input(in_);
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = wrap_angle(x[i]);  // SPEC 0.3
}

bool WrapAngle::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                engine::JacobianSink& J) const {
  for (int i = 0; i < ev.input_size(in_); ++i) J.input(i, in_, i, 1.0);
  return true;
}

std::string WrapAngle::nondifferentiable(const engine::Eval& ev) const {
  const auto x = ev.input(in_);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (wrap_angle(x[i]) == std::numbers::pi)
      return (x.size() == 1 ? std::string("input") : "input element " + std::to_string(i + 1)) +
             " at an odd multiple of pi, where the wrapped angle jumps from pi to -pi: the value "
             "pi (the side below) and slope 1 are taken";
  return "";
}

}  // namespace blocks

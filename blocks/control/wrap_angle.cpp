#include "blocks/control/wrap_angle.h"

#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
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

}  // namespace blocks

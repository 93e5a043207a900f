#include "blocks/math/abs.h"

#include <memory>

#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kAbsRegistration{
    {.type = "Abs",
     .category = "math",
     .summary = "Element-wise absolute value",
     .ports = {},
     .params = {},
     .equation = "y = |u|",
     .reference = "",
     .notes = "Stateless; out feeds through. No zero crossing (continuous output)."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Abs>(id);
    }};

bool Abs::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                          engine::JacobianSink& J) const {
  const auto u = ev.input(in_);
  for (Eigen::Index k = 0; k < u.size(); ++k)
    J.input(static_cast<int>(k), in_, static_cast<int>(k), u[k] < 0 ? -1.0 : 1.0);
  return true;
}

std::string Abs::nondifferentiable(const engine::Eval& ev) const {
  const auto u = ev.input(in_);
  for (Eigen::Index k = 0; k < u.size(); ++k)
    if (u[k] == 0.0)
      return (u.size() == 1 ? std::string("input") : "input element " + std::to_string(k + 1)) +
             " is 0, where |u| has a kink: the side u > 0 (slope 1) is taken";
  return "";
}

}  // namespace blocks

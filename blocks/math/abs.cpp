#include "blocks/math/abs.h"

#include <memory>

#include "engine/loading/attributes.h"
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

}  // namespace blocks

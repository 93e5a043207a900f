#include "blocks/sources/clock.h"

#include <memory>

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kClockRegistration{
    {.type = "Clock",
     .category = "sources",
     .summary = "Simulation time",
     .params = {},
     .equation = "y = t",
     .reference = "",
     .notes = "Stateless, continuous."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Clock>(id);
    }};

bool Clock::output_jacobian(engine::OutputPort, const engine::Eval&, engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks

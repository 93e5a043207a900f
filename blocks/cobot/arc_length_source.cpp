#include "blocks/cobot/arc_length_source.h"

#include <memory>

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kArcLengthSourceRegistration{
    {.type = "ArcLengthSource",
     .category = "cobot",
     .summary = "Arc length s = s0 + U t of the reference motion, and its speed U",
     .params = {{"U", "double", "0.5", "m/s", "speed (signed; SPEC 5.1: 0.5)", ""},
                {"s0", "double", "0", "m", "arc length at t = 0", ""}},
     .equation = "s = s0 + U t",
     .reference = "Fig 5.7; S-60",
     .notes = "No inputs, no state; s depends on time only."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<ArcLengthSource>(id, p.get<double>("U"), p.get<double>("s0"));
    }};

}  // namespace blocks

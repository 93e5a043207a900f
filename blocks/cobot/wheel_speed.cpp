#include "blocks/cobot/wheel_speed.h"

#include <memory>

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kWheelSpeedRegistration{
    {.type = "WheelSpeed",
     .category = "cobot",
     .summary = "Wheel speed u_i = U / sigma_i",
     .params = {},
     .equation = "u_i = U / sigma_i",
     .reference = "Fig 5.4; (4.14) corrected / S-24 (ER-2)",
     .notes = "Stateless; feeds through from both inputs. Throws unless sigma_i > 0."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WheelSpeed>(id);
    }};

}  // namespace blocks

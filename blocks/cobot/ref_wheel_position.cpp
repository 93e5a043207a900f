#include "blocks/cobot/ref_wheel_position.h"

#include <memory>

#include "blocks/cobot/wheel_tangent.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kRefWheelPositionRegistration{
    {.type = "RefWheelPosition",
     .category = "cobot",
     .summary = "Reference wheel position r_i = L_i(R, E_i)",
     .params = wheel_geometry_param_docs(),
     .equation = "r_i = [X, Y] + l_i e_r (prototype); + d e_t (offset)",
     .reference = "Fig 5.6; (4.2), (5.1), (5.2) / S-14, S-73",
     .notes = "Stateless; feeds through from R and E. Defined everywhere (no guard)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<RefWheelPosition>(id, wheel_geometry_from(p));
    }};

}  // namespace blocks

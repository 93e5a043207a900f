#include "blocks/cobot/steering_rate.h"

#include <memory>

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSteeringRateRegistration{
    {.type = "SteeringRate",
     .category = "cobot",
     .summary = "Steering rate phi_dot_i = u_i t_i x kappa_i n_i",
     .params = {},
     .equation = "phi_dot_i = u_i (t_x kn_y - t_y kn_x)",
     .reference = "Fig 5.4; (4.1) / S-13 (ER-7)",
     .notes = "Stateless; feeds through from all inputs."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<SteeringRate>(id);
    }};

}  // namespace blocks

#pragma once
/// Reference wheel position (Fig 5.6): the wheel operator applied to the references.
///
///   r_i,r = L_i(R(s), E_i(s))                                       eq. (4.2) / S-14, S-73
///         = [X, Y] + l_i e_r,i               (prototype, eqs. (5.1), (5.2) / S-37, S-38)
///         = [X, Y] + l_i e_r,i + d e_t,i     (offset, blocks/cobot/wheel_geometry.h)
///
/// Parameters geometry (prototype | offset), d [m], l_u [m/rad] as WheelTangent; the geometry
/// object is built once in the constructor. Stateless; r_i feeds through from R and E. Defined
/// everywhere (no SPEC 2.9 guard: the position exists where the tangent does not).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "blocks/cobot/inputs.h"
#include "blocks/cobot/wheel_geometry.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class RefWheelPosition final : public engine::Block {
 public:
  RefWheelPosition(std::string id, std::unique_ptr<const cobot::WheelGeometry> geometry)
      : Block(std::move(id), "RefWheelPosition"), geometry_(std::move(geometry)) {
    ENGINE_DEMAND(geometry_ != nullptr);
    R_ = declare_input("R", engine::Shape::vector(3), "m", "R = [X, Y, l_u theta]");
    E_ = declare_input("E", engine::Shape::vector(2), "m, rad", "E_i = [l_i, alpha_i]");
    declare_output("r_i", engine::Shape::vector(2), &RefWheelPosition::calc_r, {R_, E_}, "m",
                   "wheel position");
  }
  const cobot::WheelGeometry& geometry() const { return *geometry_; }

 private:
  void calc_r(const engine::Eval& ev, engine::VectorRef r) const {
    r = geometry_->position(cobot_inputs::vec3(ev, R_), cobot_inputs::vec2(ev, E_));  // S-73
  }

  std::unique_ptr<const cobot::WheelGeometry> geometry_;
  engine::InputPort R_, E_;
};

}  // namespace blocks

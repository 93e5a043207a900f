#pragma once
/// Steering rate of wheel i from its speed, tangent and curvature vector.
///
///   φ̇_i = u_i · (t_i × κ_i n_i)                                    eq. (4.1) / S-13
///
/// u_i is the wheel speed of eq. (4.14) / S-24, t_i the unit tangent of eq. (4.6) / S-17,
/// κ_i n_i the curvature vector of eq. (4.25) / S-30; φ̇_i is the world-frame steering rate.
///
/// Stateless. phi_dot_i feeds through from all three inputs. The planar cross product is
/// a × b = a_x b_y − a_y b_x (SPEC 0.3); the printed (4.1) drops the index i (ER-7).

#include <string>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class SteeringRate final : public engine::Block {
 public:
  explicit SteeringRate(std::string id) : Block(std::move(id), "SteeringRate") {
    u_ = declare_input("u_i", engine::Shape::scalar(), "m/s", "wheel speed");
    t_ = declare_input("t_i", engine::Shape::vector(2), "-", "wheel unit tangent");
    kn_ = declare_input("kn_i", engine::Shape::vector(2), "1/m", "wheel curvature vector");
    declare_output("phi_dot_i", engine::Shape::scalar(), &SteeringRate::calc_phi_dot, {u_, t_, kn_},
                   "rad/s", "world steering rate");
  }

 private:
  void calc_phi_dot(const engine::Eval& ev, engine::VectorRef phi_dot) const {
    const double u = ev.input(u_)[0];
    const auto t = ev.input(t_);
    const auto kn = ev.input(kn_);
    phi_dot[0] = u * (t[0] * kn[1] - t[1] * kn[0]);  // planar t_i × κ_i n_i, eq. (4.1)
  }

  engine::InputPort u_, t_, kn_;
};

}  // namespace blocks

#include "blocks/cobot/wheel_kinematics.h"

#include <cmath>

#include "blocks/cobot/inputs.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/math/checks.h"
#include "engine/errors.h"
#include "engine/eval.h"

namespace blocks {
namespace {

using engine::InputPort;

double checked_l_u(double l_u) {
  if (!(l_u > 0.0) || !std::isfinite(l_u))
    throw engine::ParameterError(
        "l_u", "attribute 'l_u': expected a unit constant > 0 m/rad, got " + checks::num(l_u));
  return l_u;
}

// The closed form S-41..S-49 at the block's inputs.
cobot::WheelKinematics closed(const engine::Eval& ev, InputPort R, InputPort T, InputPort kN,
                              InputPort E, InputPort dE, InputPort ddE, double U, double l_u) {
  return cobot::closed_form(cobot_inputs::path(ev, R, T, kN), cobot_inputs::resize(ev, E, dE, ddE),
                            U, l_u);
}

// The closed form for outputs that depend on R, T, E, E' only: kappaN and E'' enter a_i alone,
// so they are passed as zeros (and need not be connected to anything in particular).
cobot::WheelKinematics first_order(const engine::Eval& ev, InputPort R, InputPort T, InputPort E,
                                   InputPort dE, double U, double l_u) {
  const cobot::PathPoint p{cobot_inputs::vec3(ev, R), cobot_inputs::vec3(ev, T),
                           Eigen::Vector3d::Zero()};
  const cobot::ResizePoint e{cobot_inputs::vec2(ev, E), cobot_inputs::vec2(ev, dE),
                             Eigen::Vector2d::Zero()};
  return cobot::closed_form(p, e, U, l_u);
}

}  // namespace

WheelKinematics::WheelKinematics(std::string id, double l_u)
    : Block(std::move(id), "WheelKinematics"), geometry_(checked_l_u(l_u)) {
  R_ = declare_input("R", engine::Shape::vector(3), "m");
  T_ = declare_input("T", engine::Shape::vector(3), "-");
  kN_ = declare_input("kN", engine::Shape::vector(3), "1/m");
  E_ = declare_input("E", engine::Shape::vector(2), "m, rad");
  dE_ = declare_input("dE", engine::Shape::vector(2), "-, rad/m");
  ddE_ = declare_input("ddE", engine::Shape::vector(2), "1/m, rad/m^2");
  U_ = declare_input("U", engine::Shape::scalar(), "m/s");
  const engine::Feedthrough first{R_, T_, E_, dE_};
  declare_output("t_i", engine::Shape::vector(2), &WheelKinematics::calc_t, first, "-");
  declare_output("kn_i", engine::Shape::vector(2), &WheelKinematics::calc_kn,
                 {R_, T_, kN_, E_, dE_, ddE_}, "1/m");
  declare_output("sigma_i", engine::Shape::scalar(), &WheelKinematics::calc_sigma, first, "-");
  declare_output("u_i", engine::Shape::scalar(), &WheelKinematics::calc_u, {R_, T_, E_, dE_, U_},
                 "m/s");
  declare_output("phi_dot_i", engine::Shape::scalar(), &WheelKinematics::calc_phi_dot,
                 engine::Feedthrough::all(), "rad/s");
  declare_output("r_i", engine::Shape::vector(2), &WheelKinematics::calc_r, {R_, E_}, "m");
  declare_output("phi_i", engine::Shape::scalar(), &WheelKinematics::calc_phi, first, "rad");
}

void WheelKinematics::calc_t(const engine::Eval& ev, engine::VectorRef y) const {
  y = first_order(ev, R_, T_, E_, dE_, 1.0, l_u()).t;  // t_i, S-42
}

void WheelKinematics::calc_kn(const engine::Eval& ev, engine::VectorRef y) const {
  y = closed(ev, R_, T_, kN_, E_, dE_, ddE_, 1.0, l_u()).kn;  // kappa_i n_i, S-44
}

void WheelKinematics::calc_sigma(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = first_order(ev, R_, T_, E_, dE_, 1.0, l_u()).sigma;  // sigma_i = 1/|v_i|, S-41
}

void WheelKinematics::calc_u(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = first_order(ev, R_, T_, E_, dE_, ev.input(U_)[0], l_u()).u;  // u_i = U |v_i|, S-41
}

void WheelKinematics::calc_phi_dot(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = closed(ev, R_, T_, kN_, E_, dE_, ddE_, ev.input(U_)[0], l_u()).phi_dot;  // S-46
}

void WheelKinematics::calc_r(const engine::Eval& ev, engine::VectorRef y) const {
  y = geometry_.position(cobot_inputs::vec3(ev, R_), cobot_inputs::vec2(ev, E_));  // r_i, S-73
}

void WheelKinematics::calc_phi(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = first_order(ev, R_, T_, E_, dE_, 1.0, l_u()).phi;  // phi_i, S-47 / S-75
}

}  // namespace blocks

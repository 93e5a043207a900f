#include "blocks/cobot/wheel_kinematics.h"

#include <cmath>

#include "blocks/cobot/inputs.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"
#include "engine/model/eval.h"

namespace blocks {
namespace {

using engine::InputPort;

double checked_l_u(double l_u) {
  if (!(l_u > 0.0) || !std::isfinite(l_u))
    throw engine::ParameterError(
        "l_u", "attribute 'l_u': expected a unit constant > 0 m/rad, got " + checks::num(l_u));
  return l_u;
}

}  // namespace

const engine::BlockRegistration kWheelKinematicsRegistration{
    {.type = "WheelKinematics",
     .category = "cobot",
     .summary = "Closed-form wheel kinematics (prototype): tangent, curvature, speeds, angle",
     .params = {{"l_u", "double", "1", "m/rad", "unit constant: theta = R_3 / l_u", "", "> 0"}},
     .equation = "v_i = T_xy + l' e_r + l omega e_t, a_i = kN_xy + (l'' - l omega^2) e_r + "
                 "(2 l' omega + l omega') e_t; sigma_i = 1/|v_i|, t_i = v_i/|v_i|, kn_i = "
                 "a_i/|v_i|^2 - (v_i.a_i) v_i/|v_i|^4, u_i = U |v_i|, phi_dot_i = U (v_i x "
                 "a_i)/|v_i|^2",
     .reference = "SPEC 2.9: S-39..S-49; S-73, S-75",
     .notes = "Stateless. r_i feeds through from R, E; t_i, sigma_i, phi_i from R, T, E, dE; "
              "u_i also from U; kn_i from R, T, kN, E, dE, ddE; phi_dot_i from all. All "
              "outputs but r_i throw when |v_i| < 1e-9 (SPEC 2.9 guard)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WheelKinematics>(id, p.get<double>("l_u"));
    }};

WheelKinematics::WheelKinematics(std::string id, double l_u)
    : Block(std::move(id), "WheelKinematics"), geometry_(checked_l_u(l_u)) {
  R_ = declare_input("R", engine::Shape::vector(3), "m", "R");
  T_ = declare_input("T", engine::Shape::vector(3), "-", "T = dR/ds");
  kN_ = declare_input("kN", engine::Shape::vector(3), "1/m", "kappaN");
  E_ = declare_input("E", engine::Shape::vector(2), "m, rad", "E_i");
  dE_ = declare_input("dE", engine::Shape::vector(2), "-, rad/m", "E_i'");
  ddE_ = declare_input("ddE", engine::Shape::vector(2), "1/m, rad/m^2", "E_i''");
  U_ = declare_input("U", engine::Shape::scalar(), "m/s", "workspace speed");
  const engine::Feedthrough first{R_, T_, E_, dE_};
  first_ = declare_cache("first", &WheelKinematics::calc_first, first);
  second_ = declare_cache("second", &WheelKinematics::calc_second, {R_, T_, kN_, E_, dE_, ddE_});
  declare_output("t_i", engine::Shape::vector(2), &WheelKinematics::calc_t, first, "-",
                 "wheel unit tangent");
  declare_output("kn_i", engine::Shape::vector(2), &WheelKinematics::calc_kn,
                 {R_, T_, kN_, E_, dE_, ddE_}, "1/m", "wheel curvature vector");
  declare_output("sigma_i", engine::Shape::scalar(), &WheelKinematics::calc_sigma, first, "-",
                 "ds/ds_i");
  declare_output("u_i", engine::Shape::scalar(), &WheelKinematics::calc_u, {R_, T_, E_, dE_, U_},
                 "m/s", "wheel speed");
  declare_output("phi_dot_i", engine::Shape::scalar(), &WheelKinematics::calc_phi_dot,
                 engine::Feedthrough::all(), "rad/s", "world steering rate");
  declare_output("r_i", engine::Shape::vector(2), &WheelKinematics::calc_r, {R_, E_}, "m",
                 "wheel position");
  declare_output("phi_i", engine::Shape::scalar(), &WheelKinematics::calc_phi, first, "rad",
                 "atan2(t_i,y, t_i,x) in (-pi, pi]");
}

void WheelKinematics::calc_first(const engine::Eval& ev, cobot::ClosedFormFirst& f) const {
  // kappaN and E'' enter a_i alone: the first stage reads R, T, E, E' (S-48, S-41, S-42).
  f = cobot::closed_form_first(
      cobot::PathPoint{cobot_inputs::vec3(ev, R_), cobot_inputs::vec3(ev, T_),
                       Eigen::Vector3d::Zero()},
      cobot::ResizePoint{cobot_inputs::vec2(ev, E_), cobot_inputs::vec2(ev, dE_),
                         Eigen::Vector2d::Zero()},
      0.0, l_u());
}

void WheelKinematics::calc_second(const engine::Eval& ev, cobot::WheelKinematics& k) const {
  k = cobot::closed_form_second(ev.cache(first_), cobot_inputs::vec3(ev, kN_),
                                cobot_inputs::vec2(ev, ddE_), 1.0);  // S-49, S-43..S-46
}

void WheelKinematics::calc_t(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.cache(first_).k.t;  // t_i, S-42
}

void WheelKinematics::calc_kn(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.cache(second_).kn;  // kappa_i n_i, S-44
}

void WheelKinematics::calc_sigma(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.cache(first_).k.sigma;  // sigma_i = 1/|v_i|, S-41
}

void WheelKinematics::calc_u(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(U_)[0] * ev.cache(first_).speed;  // u_i = U |v_i|, S-41
}

void WheelKinematics::calc_phi_dot(const engine::Eval& ev, engine::VectorRef y) const {
  const cobot::WheelKinematics& k = ev.cache(second_);
  y[0] = ev.input(U_)[0] * cobot::cross2(k.v, k.a) / k.Q;  // phi_dot_i = U (v x a)/|v|^2, S-46
}

void WheelKinematics::calc_r(const engine::Eval& ev, engine::VectorRef y) const {
  y = geometry_.position(cobot_inputs::vec3(ev, R_), cobot_inputs::vec2(ev, E_));  // r_i, S-73
}

void WheelKinematics::calc_phi(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.cache(first_).k.phi;  // phi_i, S-47 / S-75
}

}  // namespace blocks

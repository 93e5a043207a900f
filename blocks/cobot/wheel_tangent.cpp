#include "blocks/cobot/wheel_tangent.h"

#include <cmath>

#include "blocks/cobot/inputs.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

using cobot_inputs::vec2;
using cobot_inputs::vec3;

std::unique_ptr<const cobot::WheelGeometry> make_wheel_geometry(const std::string& geometry,
                                                                double d, double l_u) {
  if (!(l_u > 0.0) || !std::isfinite(l_u))
    throw engine::ParameterError(
        "l_u", "attribute 'l_u': expected a unit constant > 0 m/rad, got " + checks::num(l_u));
  checks::finite("d", d);
  if (geometry == "prototype") {
    if (d != 0.0)
      throw engine::ParameterError(
          "d", "attribute 'd': the wheel offset d = " + checks::num(d) +
                   " m applies only to geometry=\"offset\" (geometry is \"prototype\", "
                   "eqs. (5.1), (5.2), whose wheel sits on the slide axis)");
    return std::make_unique<cobot::PrototypeGeometry>(l_u);
  }
  if (geometry == "offset")
    return std::make_unique<cobot::OffsetGeometry>(d, l_u);
  const std::string msg =
      "attribute 'geometry': expected 'prototype' or 'offset', got '" + geometry + "'";
  throw engine::ParameterError("geometry", msg);
}

std::unique_ptr<const cobot::WheelGeometry> wheel_geometry_from(engine::Attributes& p) {
  const std::string kind = p.get<std::string>("geometry");
  const double d = p.get<double>("d");
  const double l_u = p.get<double>("l_u");
  return make_wheel_geometry(kind, d, l_u);
}

std::vector<engine::ParamDoc> wheel_geometry_param_docs() {
  return {{"geometry", "string", "prototype", "-",
           "wheel operator: prototype (eqs. (5.1), (5.2): r_i = [X, Y] + l_i e_r) | offset "
           "(r_i = [X, Y] + l_i e_r + d e_t)",
           "", "prototype | offset"},
          {"d", "double", "0", "m",
           "perpendicular wheel offset from the slide, towards e_t (offset only; must be 0 for "
           "prototype)",
           "", "finite"},
          {"l_u", "double", "1", "m/rad", "unit constant: theta = R_3 / l_u", "", "> 0"}};
}

const engine::BlockRegistration kWheelTangentRegistration{
    {.type = "WheelTangent",
     .category = "cobot",
     .summary = "Wheel tangent t_i, Jacobians J_i(R), J_i(E) and speed ratio ds/ds_i",
     .params = wheel_geometry_param_docs(),
     .equation = "Q_i = |J_R T + J_E E'|^2, sigma_i = Q_i^(-1/2), t_i = (J_R T + J_E E') "
                 "sigma_i",
     .reference = "Fig 5.4; (4.4)-(4.6), (4.13) corrected / S-16, S-17, S-23 (ER-1)",
     .notes = "Stateless. J_R, J_E feed through from R, E; t_i, sigma_i from all inputs. "
              "t_i, sigma_i throw when |v_i| < 1e-9 (SPEC 2.9 guard)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WheelTangent>(id, wheel_geometry_from(p));
    }};

const engine::BlockRegistration kWheelCurvatureRegistration{
    {.type = "WheelCurvature",
     .category = "cobot",
     .summary = "Wheel curvature vector kappa_i n_i by the chapter-4 route",
     .params = wheel_geometry_param_docs(),
     .equation = "kn_i = M_R T s^2 + J_R kN s^2 + J_R T s'' + M_E E' s^2 + J_E E'' s^2 + "
                 "J_E E' s'' (s = sigma_i, s'' = d2s/ds_i^2 = -(dQ_i/ds_i)/(2 Q_i^1.5))",
     .reference = "Fig 5.4; (4.15)-(4.31) corrected / S-28..S-36, S-30 (ER-3..ER-6)",
     .notes = "Stateless; feeds through from all inputs. Throws when |v_i| < 1e-9."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WheelCurvature>(id, wheel_geometry_from(p));
    }};

// ---- WheelTangent --------------------------------------------------------------------------

WheelTangent::WheelTangent(std::string id, std::unique_ptr<const cobot::WheelGeometry> geometry)
    : Block(std::move(id), "WheelTangent"), geometry_(std::move(geometry)) {
  ENGINE_DEMAND(geometry_ != nullptr);
  R_ = declare_input("R", engine::Shape::vector(3), "m", "R = [X, Y, l_u theta]");
  T_ = declare_input("T", engine::Shape::vector(3), "-", "T = dR/ds");
  E_ = declare_input("E", engine::Shape::vector(2), "m, rad", "E_i = [l_i, alpha_i]");
  dE_ = declare_input("dE", engine::Shape::vector(2), "-, rad/m", "E_i'");
  declare_output("t_i", engine::Shape::vector(2), &WheelTangent::calc_t, engine::Feedthrough::all(),
                 "-", "wheel unit tangent");
  declare_output("J_R", engine::Shape::matrix(2, 3), &WheelTangent::calc_J_R, {R_, E_}, "-",
                 "J_i(R) = dr_i/dR (column-major)");
  declare_output("J_E", engine::Shape::matrix(2, 2), &WheelTangent::calc_J_E, {R_, E_}, "-, m/rad",
                 "J_i(E) = dr_i/dE_i (column-major)");
  declare_output("sigma_i", engine::Shape::scalar(), &WheelTangent::calc_sigma,
                 engine::Feedthrough::all(), "-", "sigma_i = ds/ds_i");
}

void WheelTangent::calc_t(const engine::Eval& ev, engine::VectorRef y) const {
  const cobot::WheelTangentTerms k =  // S-16, S-23, then t_i, eq. (4.6) / S-17
      cobot::chapter4_tangent(*geometry_, vec3(ev, R_), vec3(ev, T_), vec2(ev, E_), vec2(ev, dE_));
  y = k.t;
}

void WheelTangent::calc_J_R(const engine::Eval& ev, engine::VectorRef y) const {
  const cobot::WheelDerivatives w = geometry_->eval(vec3(ev, R_), vec2(ev, E_));
  Eigen::Map<Eigen::Matrix<double, 2, 3>>(y.data()) = w.J_R;  // J_i(R), eq. (4.4) / S-16
}

void WheelTangent::calc_J_E(const engine::Eval& ev, engine::VectorRef y) const {
  const cobot::WheelDerivatives w = geometry_->eval(vec3(ev, R_), vec2(ev, E_));
  Eigen::Map<Eigen::Matrix2d>(y.data()) = w.J_E;  // J_i(E), eq. (4.5) / S-16
}

void WheelTangent::calc_sigma(const engine::Eval& ev, engine::VectorRef y) const {
  const cobot::WheelTangentTerms k =
      cobot::chapter4_tangent(*geometry_, vec3(ev, R_), vec3(ev, T_), vec2(ev, E_), vec2(ev, dE_));
  y[0] = k.sigma;  // sigma_i = Q_i^(-1/2), eq. (4.13) corrected / S-23
}

// ---- WheelCurvature ------------------------------------------------------------------------

WheelCurvature::WheelCurvature(std::string id, std::unique_ptr<const cobot::WheelGeometry> geometry)
    : Block(std::move(id), "WheelCurvature"), geometry_(std::move(geometry)) {
  ENGINE_DEMAND(geometry_ != nullptr);
  R_ = declare_input("R", engine::Shape::vector(3), "m", "R");
  T_ = declare_input("T", engine::Shape::vector(3), "-", "T = dR/ds");
  kN_ = declare_input("kN", engine::Shape::vector(3), "1/m", "kappaN = d2R/ds2");
  E_ = declare_input("E", engine::Shape::vector(2), "m, rad", "E_i");
  dE_ = declare_input("dE", engine::Shape::vector(2), "-, rad/m", "E_i'");
  ddE_ = declare_input("ddE", engine::Shape::vector(2), "1/m, rad/m^2", "E_i''");
  declare_output("kn_i", engine::Shape::vector(2), &WheelCurvature::calc_kn,
                 engine::Feedthrough::all(), "1/m", "kappa_i n_i = dt_i/ds_i");
}

void WheelCurvature::calc_kn(const engine::Eval& ev, engine::VectorRef y) const {
  // U only scales u_i and phi_dot_i, which this block does not output.
  const cobot::WheelKinematics k =
      cobot::chapter4_route(*geometry_, cobot_inputs::path(ev, R_, T_, kN_),
                            cobot_inputs::resize(ev, E_, dE_, ddE_), 1.0);
  y = k.kn;  // kappa_i n_i, eq. (4.25) / S-30, with S-28, S-29, S-31..S-35
}

}  // namespace blocks

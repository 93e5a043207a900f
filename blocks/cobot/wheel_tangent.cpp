#include "blocks/cobot/wheel_tangent.h"

#include <cmath>

#include "blocks/cobot/inputs.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/model/eval.h"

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

// ---- WheelTangent --------------------------------------------------------------------------

WheelTangent::WheelTangent(std::string id, std::unique_ptr<const cobot::WheelGeometry> geometry)
    : Block(std::move(id), "WheelTangent"), geometry_(std::move(geometry)) {
  ENGINE_DEMAND(geometry_ != nullptr);
  R_ = declare_input("R", engine::Shape::vector(3), "m");
  T_ = declare_input("T", engine::Shape::vector(3), "-");
  E_ = declare_input("E", engine::Shape::vector(2), "m, rad");
  dE_ = declare_input("dE", engine::Shape::vector(2), "-, rad/m");
  declare_output("t_i", engine::Shape::vector(2), &WheelTangent::calc_t, engine::Feedthrough::all(),
                 "-");
  declare_output("J_R", engine::Shape::matrix(2, 3), &WheelTangent::calc_J_R, {R_, E_}, "-");
  declare_output("J_E", engine::Shape::matrix(2, 2), &WheelTangent::calc_J_E, {R_, E_}, "-, m/rad");
  declare_output("sigma_i", engine::Shape::scalar(), &WheelTangent::calc_sigma,
                 engine::Feedthrough::all(), "-");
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
  R_ = declare_input("R", engine::Shape::vector(3), "m");
  T_ = declare_input("T", engine::Shape::vector(3), "-");
  kN_ = declare_input("kN", engine::Shape::vector(3), "1/m");
  E_ = declare_input("E", engine::Shape::vector(2), "m, rad");
  dE_ = declare_input("dE", engine::Shape::vector(2), "-, rad/m");
  ddE_ = declare_input("ddE", engine::Shape::vector(2), "1/m, rad/m^2");
  declare_output("kn_i", engine::Shape::vector(2), &WheelCurvature::calc_kn,
                 engine::Feedthrough::all(), "1/m");
}

void WheelCurvature::calc_kn(const engine::Eval& ev, engine::VectorRef y) const {
  // U only scales u_i and phi_dot_i, which this block does not output.
  const cobot::WheelKinematics k =
      cobot::chapter4_route(*geometry_, cobot_inputs::path(ev, R_, T_, kN_),
                            cobot_inputs::resize(ev, E_, dE_, ddE_), 1.0);
  y = k.kn;  // kappa_i n_i, eq. (4.25) / S-30, with S-28, S-29, S-31..S-35
}

}  // namespace blocks

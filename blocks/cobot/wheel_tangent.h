#pragma once
/// WheelTangent and WheelCurvature: the chapter-4 route of Fig 5.4 for any wheel operator
/// L_i (blocks/cobot/wheel_geometry.h), in the evaluation order of SPEC 2.7.
///
/// WheelTangent, eqs. (4.4)-(4.6), (4.13) corrected (ER-1) / S-16, S-17, S-23:
///
///   J_i(R) = dr_i/dR,  J_i(E) = dr_i/dE_i                                 eq. (4.4)/(4.5), S-16
///   Q_i = |J_i(R) T + J_i(E) E_i'|^2,  sigma_i = ds/ds_i = Q_i^(-1/2)      eq. (4.13), S-23
///   t_i = J_i(R) T sigma_i + J_i(E) E_i' sigma_i                          eq. (4.6),  S-17
///
/// J_R and J_E are written column-major in their signals.
///
/// WheelCurvature, eqs. (4.15)-(4.31) corrected (ER-3..ER-6) / S-28..S-36, S-30:
///
///   kappa_i n_i = M_R,i T sigma_i^2 + J_i(R) kappaN sigma_i^2 + J_i(R) T d2s/ds_i^2
///               + M_E,i E_i' sigma_i^2 + J_i(E) E_i'' sigma_i^2 + J_i(E) E_i' d2s/ds_i^2   (4.25)
///   d2s/ds_i^2 = -(dQ_i/ds_i) / (2 Q_i^(3/2))                                             (4.26)
///
/// Inputs as WheelTangent's plus kappaN = d2R/ds2 and E_i''; the output is kappa_i n_i, the
/// wheel curvature vector.
///
/// Parameters (both blocks): geometry = prototype (eqs. (5.1), (5.2)) | offset (wheel at
/// perpendicular offset d [m] from its slide, wheel_geometry.h), l_u [m/rad]. The geometry
/// object is built once in the constructor (a parameter, not state). WheelCurvature recomputes
/// J, H and sigma_i itself (Fig 5.4's "+ J, sigma" wires are internal here).
///
/// Stateless. J_R and J_E feed through from R and E only; t_i, sigma_i from all four inputs;
/// kn_i from all six. t_i, sigma_i and kn_i throw std::domain_error when |v_i| < 1e-9 (wheel at
/// the instantaneous centre of rotation, SPEC 2.9 guard); J_R, J_E stay defined there. The
/// calc functions do not allocate (fixed-size Eigen types throughout).

#include <memory>
#include <string>

#include <vector>

#include "blocks/cobot/wheel_geometry.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/registry.h"

namespace blocks {

/// Wheel operator from the block parameters: "prototype" (d must be 0) or "offset".
/// Throws engine::ParameterError naming geometry, d or l_u.
std::unique_ptr<const cobot::WheelGeometry> make_wheel_geometry(const std::string& geometry,
                                                                double d, double l_u);
/// The wheel operator from the attributes geometry, d and l_u (WheelTangent, WheelCurvature,
/// RefWheelPosition), with their documented defaults.
std::unique_ptr<const cobot::WheelGeometry> wheel_geometry_from(engine::Attributes& p);
/// The datasheet entries of those attributes.
std::vector<engine::ParamDoc> wheel_geometry_param_docs();

class WheelTangent final : public engine::Block {
 public:
  WheelTangent(std::string id, std::unique_ptr<const cobot::WheelGeometry> geometry);
  const cobot::WheelGeometry& geometry() const { return *geometry_; }

 private:
  void calc_t(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_J_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_J_E(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_sigma(const engine::Eval& ev, engine::VectorRef y) const;

  std::unique_ptr<const cobot::WheelGeometry> geometry_;
  engine::InputPort R_, T_, E_, dE_;
};

class WheelCurvature final : public engine::Block {
 public:
  WheelCurvature(std::string id, std::unique_ptr<const cobot::WheelGeometry> geometry);
  const cobot::WheelGeometry& geometry() const { return *geometry_; }

 private:
  void calc_kn(const engine::Eval& ev, engine::VectorRef y) const;

  std::unique_ptr<const cobot::WheelGeometry> geometry_;
  engine::InputPort R_, T_, kN_, E_, dE_, ddE_;
};

}  // namespace blocks

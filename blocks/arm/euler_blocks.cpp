#include "blocks/arm/euler_blocks.h"

#include <cmath>
#include <memory>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks::arm {

using engine::Shape;

const engine::BlockRegistration kEulerToRotationRegistration{
    {.type = "EulerToRotation",
     .category = "arm",
     .summary = "Rotation matrix of Euler angles: roll-yaw-roll, roll-pitch-yaw or "
                "roll-pitch-roll",
     .params = {{"convention", "string", "", "-",
                 "ryr: Rz Rx' Rz'' | rpy: Rz Ry' Rx'' | rpr: Rz Ry' Rz''", "rpy",
                 "ryr | rpy | rpr"}},
     .equation = "R = R_z(a1) R_x(a2) R_z(a3) | R_z(a1) R_y(a2) R_x(a3) | R_z(a1) R_y(a2) "
                 "R_z(a3)",
     .reference = "SPEC 8.3 K-10, K-11, K-12 (EK-8, EK-10, EK-11)",
     .notes = "Stateless; feeds through."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<EulerToRotation>(
          id, euler_convention(p.require<std::string>("convention")));
    }};

const engine::BlockRegistration kRotationToEulerRegistration{
    {.type = "RotationToEuler",
     .category = "arm",
     .summary = "Euler angles of a rotation matrix, with the alternative triple and a "
                "singular-case flag",
     .params = {{"convention", "string", "", "-", "ryr | rpy | rpr", "ryr", "ryr | rpy | rpr"},
                {"singular_tol", "double", "1e-9", "-",
                 "singular when sin (ryr, rpr) or cos (rpy) of the middle angle <= this", "",
                 "[0, 0.1)"}},
     .equation = "ryr: b = atan2(sqrt(r31^2+r32^2), r33), a = atan2(r13, -r23), g = atan2(r31, "
                 "r32); rpy: th = atan2(-r31, sqrt(r11^2+r21^2)), phi = atan2(r21, r11), phit "
                 "= atan2(r32, r33); rpr: lam = atan2(sqrt(r13^2+r23^2), r33), vt = atan2(r23, "
                 "r13), sig = atan2(r32, -r31); singular: see SPEC 8.3",
     .reference = "SPEC 8.3 K-10, K-11, K-12 extraction; EK-9, EK-11..EK-14",
     .notes = "Stateless; feeds through."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const auto c = euler_convention(p.require<std::string>("convention"));
      return std::make_unique<RotationToEuler>(id, c, p.get<double>("singular_tol"));
    }};

EulerToRotation::EulerToRotation(std::string id, EulerConvention c)
    : Block(std::move(id), "EulerToRotation"), c_(c) {
  angles_ = declare_input("angles", Shape::vector(3), "rad",
                          "(alpha beta gamma) | (phi theta phit) | (vt lam sig)");
  declare_output("R", Shape::matrix(3, 3), &EulerToRotation::calc, engine::Feedthrough::all(),
                 "-", "rotation");
}

void EulerToRotation::calc(const engine::Eval& ev, engine::VectorRef R) const {
  Eigen::Map<Eigen::Matrix3d>(R.data()) =
      euler_to_rotation(c_, Eigen::Vector3d(ev.input(angles_)));  // K-10..K-12
}

RotationToEuler::RotationToEuler(std::string id, EulerConvention c, double singular_tol)
    : Block(std::move(id), "RotationToEuler"), c_(c), tol_(singular_tol) {
  if (!(singular_tol >= 0.0) || !(singular_tol < 0.1))
    throw engine::ParameterError("singular_tol", "expected 0 <= singular_tol < 0.1, got " +
                                                     checks::num(singular_tol));
  const auto all = engine::Feedthrough::all();
  R_ = declare_input("R", Shape::matrix(3, 3), "-", "rotation");
  declare_output("angles", Shape::vector(3), &RotationToEuler::calc_angles, all, "rad",
                 "ryr: beta in [0, pi]; rpy: theta in [-pi/2, pi/2]; rpr: lam in [0, pi]; outer "
                 "angles in (-pi, pi]");
  declare_output("alt", Shape::vector(3), &RotationToEuler::calc_alt, all, "rad",
                 "alternative triple of the same matrix: ryr/rpr (a1+pi, -a2, a3+pi), rpy "
                 "(a1+pi, pi-a2, a3+pi)");
  declare_output("singular", Shape::scalar(), &RotationToEuler::calc_singular, all, "-",
                 "+1 only a1+a3 determined, -1 only the difference, 0 regular (then a3 = 0 and "
                 "a1 carries it)");
}

EulerAngles RotationToEuler::extract(const engine::Eval& ev) const {
  return rotation_to_euler(c_, Eigen::Matrix3d(ev.input_matrix(R_)), tol_);  // SPEC 8.3
}

void RotationToEuler::calc_angles(const engine::Eval& ev, engine::VectorRef y) const {
  y = extract(ev).angles;
}
void RotationToEuler::calc_alt(const engine::Eval& ev, engine::VectorRef y) const {
  y = extract(ev).alternative;
}
void RotationToEuler::calc_singular(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = extract(ev).singular;
}

}  // namespace blocks::arm

#include "blocks/arm/euler_blocks.h"

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/model/eval.h"

namespace blocks::arm {

using engine::Shape;

EulerToRotation::EulerToRotation(std::string id, EulerConvention c)
    : Block(std::move(id), "EulerToRotation"), c_(c) {
  angles_ = declare_input("angles", Shape::vector(3), "rad");
  declare_output("R", Shape::matrix(3, 3), &EulerToRotation::calc);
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
  R_ = declare_input("R", Shape::matrix(3, 3));
  declare_output("angles", Shape::vector(3), &RotationToEuler::calc_angles,
                 engine::Feedthrough::all(), "rad");
  declare_output("alt", Shape::vector(3), &RotationToEuler::calc_alt, engine::Feedthrough::all(),
                 "rad");
  declare_output("singular", Shape::scalar(), &RotationToEuler::calc_singular);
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

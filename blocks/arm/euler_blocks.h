#pragma once
/// Euler-angle blocks for the three conventions of Doc B section 2.5 (SPEC 8.3; math in
/// euler.h). Attribute convention = ryr | rpy | rpr.
///
/// EulerToRotation: angles (3, rad) -> R (3x3)                         K-10, K-11, K-12
/// RotationToEuler: R (3x3) -> angles (3, rad), alt (3, rad), singular (1)
///   angles    the triple in the convention's range (extraction formulas of SPEC 8.3)
///   alt       the alternative triple of the same matrix (EK-9, EK-14, K-12)
///   singular  +1 only the sum of the outer angles is determined, -1 only the difference,
///             0 regular; at a singular case the last angle is 0 and the first carries the
///             sum or difference (EK-12, EK-13)
/// Both stateless; every output feeds through from the input.

#include <string>

#include "blocks/arm/euler.h"
#include "engine/model/block.h"

namespace blocks::arm {

class EulerToRotation final : public engine::Block {
 public:
  EulerToRotation(std::string id, EulerConvention c);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef R) const;
  EulerConvention c_;
  engine::InputPort angles_;
};

class RotationToEuler final : public engine::Block {
 public:
  RotationToEuler(std::string id, EulerConvention c, double singular_tol);

 private:
  void calc_angles(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_alt(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_singular(const engine::Eval& ev, engine::VectorRef y) const;
  EulerAngles extract(const engine::Eval& ev) const;
  EulerConvention c_;
  double tol_;
  engine::InputPort R_;
};

}  // namespace blocks::arm

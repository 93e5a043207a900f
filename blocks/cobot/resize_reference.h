#pragma once
/// Resize-space reference generators of Fig 5.3: E_i(s) with its analytic derivatives.
///
/// FreeResize, proposal P-1 (SPEC 5.2; the dissertation gives no shape), x = (s - s0)/w:
///
///   l_i = l0 + dl b(x),  l_i' = (dl/w) b'(x),  l_i'' = (dl/w^2) b''(x),  alpha_i constant
///   bump:        b(x) = 64 x^3 (1-x)^3 on (0, 1), else 0    (expand and retract, b(1/2) = 1)
///   smoothstep:  b(x) = 6x^5 - 15x^4 + 10x^3 on (0, 1), 0 before, 1 after        (monotone)
///
/// ConstantSize (E-5.4.1, the chapter-7 size references): E_i = [l, alpha], E_i' = E_i'' = 0.
///
/// Both take the arc length s and give E_i = [l_i, alpha_i], E_i' = [l_i', 0] and
/// E_i'' = [l_i'', 0].
///
/// FreeResize parameters: l0 [m] 0.2, alpha [rad] (required), s0 [m] 0, w [m] 1 (> 0), dl [m]
/// 0 (0 = constant size l0), profile bump | smoothstep. Both are C^2 (l, l', l'' continuous).
/// ConstantSize parameters: l [m] 0.2, alpha [rad] (required).
///
/// UserResize: E = "l_i(s), alpha_i(s)", two muparser expressions in s [m] and the diagram
/// parameters (as WorkspaceReference's user path); E_i' and E_i'' are derived by forward-mode
/// automatic differentiation (blocks/cobot/user_curve.h), exact to rounding. `blocksim check`
/// locates a gap (E jumps) or a kink (E' jumps) of a piecewise E over check_range [m]
/// (default [0 1]); a jump of E'' alone is accepted.
/// Stateless. FreeResize's outputs feed through from s. ConstantSize's outputs do not depend on
/// s: its input only keeps the generator interface (so the two are interchangeable in a
/// diagram), and no feedthrough is declared.

#include <memory>
#include <string>
#include <vector>

#include "blocks/cobot/references.h"
#include "blocks/cobot/user_curve.h"
#include "engine/model/block.h"

namespace blocks {

class FreeResize final : public engine::Block {
 public:
  /// Every field is given by the factory (the defaults are the datasheet's).
  struct Params {
    double l0 = 0.0;     ///< base size [m]
    double alpha = 0.0;  ///< module angle alpha_i [rad]
    double s0 = 0.0;     ///< start of the window [m]
    double w = 0.0;      ///< window length [m], > 0
    double dl = 0.0;     ///< peak (bump) or final (smoothstep) change of l_i [m]
    cobot::ResizeProfile profile = cobot::ResizeProfile::kBump;
  };
  /// Throws engine::ParameterError for w <= 0 or a non-finite value.
  FreeResize(std::string id, const Params& p);

 private:
  void calc_E(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_dE(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_ddE(const engine::Eval& ev, engine::VectorRef y) const;
  cobot::ResizePoint at(const engine::Eval& ev) const;

  Params p_;
  engine::InputPort s_;
};

class UserResize final : public engine::Block {
 public:
  /// `E`: the two expressions; `params`: diagram parameters bound as constants (may be null);
  /// check_range [from, to] in m. Throws engine::ParameterError naming the attribute at fault.
  UserResize(std::string id, const std::string& E, double check_from, double check_to,
             const engine::ExpressionScope* params = nullptr);

  std::vector<std::string> check_warnings() const override;
  /// E_i, E_i', E_i'' at s [m].
  cobot::ResizePoint at(double s) const;

 private:
  void calc_E(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_dE(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_ddE(const engine::Eval& ev, engine::VectorRef y) const;

  std::unique_ptr<const cobot::UserCurve> E_;
  double check_from_ = 0.0, check_to_ = 1.0;
  engine::InputPort s_;
};

class ConstantSize final : public engine::Block {
 public:
  /// l [m], alpha [rad]; throws engine::ParameterError for a non-finite value.
  ConstantSize(std::string id, double l, double alpha);

 private:
  void calc_E(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_zero(const engine::Eval& ev, engine::VectorRef y) const;

  double l_, alpha_;
};

}  // namespace blocks

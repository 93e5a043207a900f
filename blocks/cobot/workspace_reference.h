#pragma once
/// Workspace reference generator of Fig 5.2: R(s), T = dR/ds, kappaN = d2R/ds2, all analytic.
///
///   line   (5.64)-(5.66) / S-57, h = heading (direction of travel in the plane):
///          R = [x0 + s cos h, y0 + s sin h, l_u theta0],  T = [cos h, sin h, 0],  kappaN = 0
///          (the defaults give S-57: R = [0.464, s, 0], T = [0, 1, 0])
///   helix  (5.67)-(5.69) / S-58, k = sqrt(a^2 + c^2), p = s/k:
///          R = [a cos p, a sin p, c p],  T = [-(a/k) sin p, (a/k) cos p, c/k],
///          kappaN = [-(a/k^2) cos p, -(a/k^2) sin p, 0]
///   user   R = "X(s), Y(s), R_3(s)": three muparser expressions in s [m] and the diagram
///          parameters (scalars, and elements p[k] of vector parameters, bound as constants when
///          the block is built), pi, e and muparser's functions (+ floor, ceil, fmod, pow,
///          hypot). Example: R = "a*cos(s/k), a*sin(s/k), c*s/k". The third component is
///          R_3 = l_u theta in metres. T = dR/ds and kN = d2R/ds2 are derived from R by
///          forward-mode automatic differentiation (blocks/cobot/user_curve.h), exact to
///          rounding; a piecewise R ("?:", comparisons, abs, min, max, ...) has the derivatives
///          of the piece its value takes, one-sided at a joint.
///
/// The input s is the arc length of the reference (SPEC 1.1: |T| = 1).
///
/// Parameters, by path kind (every one is accepted whatever `path` is, because the Fig 5.2
/// subsystem forwards all of them; those of other kinds are read and ignored):
///   path        line | helix | user (required)
///   x0, y0      [m]    line: start point (0.464, 0)
///   heading     [rad]  line: direction of travel, pi/2 (+Y)
///   theta0      [rad]  line: constant orientation, 0
///   a           [m]    helix: radius, 0.464;   c [m] helix: orientation pitch, 1 (a, c not both 0)
///   R           user: the expressions above (required for user; text ignored otherwise)
///   T, kN       user, optional: hand-written dR/ds and d2R/ds2, only compared with the derived
///               ones by `blocksim check` (the run uses the derived ones)
///   l_u         [m/rad] 1: converts theta0 to R_3 (line; helix and user give R_3 directly)
///   check_range [m] "[0 1]": s interval of the user-path check
///
/// check_warnings() (printed by `blocksim check`) for a user path, over check_range:
///   - joints: where the piece of a piecewise R changes between two of 1001 grid points, or
///     where T changes more than its derivatives allow a smooth piece (a kink without a
///     decision, as sqrt(x^2)) (located by bisection to adjacent doubles, UserCurve::joints),
///     R must not jump (a gap: relative 1e-9 of max(1, |R|_inf)) nor T (a kink: 1e-8); a jump
///     of kN alone is a legitimate joint (two arcs with a common tangent): no warning;
///   - a given T (kN) is compared with the derived one at 201 points (less those at a
///     joint, where either side is right): relative difference 1e-9 of max(1, |given|_inf)
///     (both are exact to rounding, ~1e-15; a constant rounded to 6 digits is off by 1e-6);
///   - ||T| - 1| > 1e-6 at 21 points and at both sides of every joint: s is then not the
///     arc length (SPEC 1.1; 1e-6 catches a constant such as k rounded to 5 digits).
/// No warnings for line and helix.
///
/// Stateless; R, T, kN feed through from s. The user expression is compiled once to a tape;
/// evaluation does not allocate and needs no scratch.

#include <memory>
#include <string>
#include <vector>

#include "blocks/cobot/resize_kinematics.h"
#include "blocks/cobot/user_curve.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/loading/expression.h"
#include "engine/model/registry.h"

namespace blocks {

class WorkspaceReference final : public engine::Block {
 public:
  enum class Path { kLine, kHelix, kUser };
  /// Every field is given by read_path_params (the defaults are the datasheet's).
  struct Params {
    Path path = Path::kLine;
    double x0 = 0.0, y0 = 0.0, heading = 0.0, theta0 = 0.0;  // line
    double a = 0.0, c = 0.0;                                 // helix
    std::string R, T, kN;                                    // user
    double l_u = 0.0;
    double check_from = 0.0, check_to = 0.0;  ///< check_range [m]
  };

  /// `params`: diagram parameters bound as constants in the user expressions (may be null).
  /// Throws engine::ParameterError naming the attribute at fault.
  WorkspaceReference(std::string id, const Params& p,
                     const engine::ExpressionScope* params = nullptr);
  ~WorkspaceReference() override;

  std::vector<std::string> check_warnings() const override;

  /// R, T, kappaN at arc length s [m] (what the outputs give). Allocates nothing.
  cobot::PathPoint at(double s) const;
  /// The same (the scratch is not used: a user path needs none).
  cobot::PathPoint at(double s, engine::BlockScratch* scratch) const;

 private:
  void calc_point(const engine::Eval& ev, cobot::PathPoint& q) const;
  void calc_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_T(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_kN(const engine::Eval& ev, engine::VectorRef y) const;

  Params p_;
  double cos_h_ = 0.0, sin_h_ = 1.0;  // line heading
  // Built in the constructor and only read after it (instantiate() is const).
  std::unique_ptr<const cobot::UserCurve> R_expr_;          // user: R(s), differentiated
  std::unique_ptr<const cobot::UserCurve> T_expr_, kN_expr_;  // user, optional: for the check
  engine::InputPort s_;
  engine::CacheSlot<cobot::PathPoint> point_;  // user path only
};

/// Reads the reference-path attributes (path, x0, y0, heading, theta0, a, c, R, T, kN, l_u,
/// check_range) shared by WorkspaceReference and the blocks that carry their own reference
/// path (ArcLengthEstimator). Throws engine::ParameterError.
WorkspaceReference::Params read_path_params(engine::Attributes& p);
/// The datasheet entries of those attributes.
std::vector<engine::ParamDoc> path_param_docs();

}  // namespace blocks

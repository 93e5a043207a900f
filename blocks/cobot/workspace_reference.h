#pragma once
/// Workspace reference generator of Fig 5.2: R(s), T = dR/ds, kappaN = d2R/ds2, all analytic.
///
///   line   (5.64)-(5.66) / S-57, h = heading (direction of travel in the plane):
///          R = [x0 + s cos h, y0 + s sin h, l_u theta0],  T = [cos h, sin h, 0],  kappaN = 0
///          (the defaults give S-57: R = [0.464, s, 0], T = [0, 1, 0])
///   helix  (5.67)-(5.69) / S-58, k = sqrt(a^2 + c^2), p = s/k:
///          R = [a cos p, a sin p, c p],  T = [-(a/k) sin p, (a/k) cos p, c/k],
///          kappaN = [-(a/k^2) cos p, -(a/k^2) sin p, 0]
///   user   R, T, kN each "e1, e2, e3": three muparser expressions in s [m] and the diagram
///          parameters (scalars, and elements p[k] of vector parameters, bound as constants when
///          the block is built), pi, e and muparser's functions (+ floor, ceil, fmod, pow,
///          hypot). Example: R = "a*cos(s/k), a*sin(s/k), c*s/k". The third component is
///          R_3 = l_u theta in metres.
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
///   R, T, kN    user: expressions as above (required for user; text ignored otherwise)
///   l_u         [m/rad] 1: converts theta0 to R_3 (line; helix and user give R_3 directly)
///   check_range [m] "[0 1]": s interval of the user-path consistency check
///
/// check_warnings() (printed by `blocksim check`) tests a user path at 21 points of
/// check_range: T against the central difference of R, kN against that of T, with h = 1e-4 m.
/// Tolerance 1e-5 relative to max(1, |value|_inf): the difference error is h^2 |f'''|/6 +
/// eps |f|/h ~ 1.7e-9 |f'''| + 2e-12 |f|, below 1e-6 for curvature radii above ~0.05 m (the
/// cobot paths have >= 0.46 m), while a wrong expression (sign, factor, frequency) is off by
/// O(1e-2..1). It also warns when ||T| - 1| > 1e-6 (s is then not the arc length, SPEC 1.1;
/// 1e-6 catches a constant such as k rounded to 5 digits). No warnings for line and helix.
///
/// Stateless; R, T, kN feed through from s. The user expressions are compiled once;
/// evaluation does not allocate.

#include <memory>
#include <string>
#include <vector>

#include "blocks/cobot/resize_kinematics.h"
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

  /// The parsers of a user path, bound to their own s (null for line and helix).
  std::unique_ptr<engine::BlockScratch> make_scratch() const override;

  /// R, T, kappaN at arc length s [m] (what the outputs give). `scratch`: from make_scratch(),
  /// owned by the caller's workspace (may be null unless the path is "user").
  cobot::PathPoint at(double s, engine::BlockScratch* scratch) const;
  /// The same with a scratch made for this call (slow for a user path: outside runs only).
  cobot::PathPoint at(double s) const;

 private:
  class UserExpr;
  struct Evaluator;
  void calc_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_T(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_kN(const engine::Eval& ev, engine::VectorRef y) const;

  Params p_;
  double cos_h_ = 0.0, sin_h_ = 1.0;  // line heading
  // Built in the constructor and only read after it (instantiate() is const).
  std::unique_ptr<const UserExpr> R_expr_, T_expr_, kN_expr_;
  engine::InputPort s_;
};

/// Reads the reference-path attributes (path, x0, y0, heading, theta0, a, c, R, T, kN, l_u,
/// check_range) shared by WorkspaceReference and the blocks that carry their own reference
/// path (ArcLengthEstimator). Throws engine::ParameterError.
WorkspaceReference::Params read_path_params(engine::Attributes& p);
/// The datasheet entries of those attributes.
std::vector<engine::ParamDoc> path_param_docs();

}  // namespace blocks

#pragma once
/// A user curve: n comma-separated muparser expressions in s (a user path R(s), a user resize
/// reference E(s)), compiled once to an expression tape and differentiated by forward-mode
/// automatic differentiation (engine/model/expr_taylor.h): the values are those of the
/// expressions evaluated by muparser, bit for bit, and every derivative is exact to rounding.
///
/// The names an expression may use: s [m], pi, e, the diagram parameters (scalars, and
/// elements p[k] of vector parameters, bound as constants when the block is built), muparser's
/// functions and blocksim's (atan2, floor, ceil, fmod, pow, hypot).
///
/// joints() finds where a piecewise curve changes piece ("?:", comparisons, abs, min, max,
/// floor, ...: the decisions of the Taylor evaluation) and compares the two sides there, which
/// is what a check needs to tell a gap (the value jumps) or a kink (the first derivative
/// jumps) from a legitimate joint (only higher derivatives jump, e.g. the curvature where two
/// arcs meet).
///
/// Immutable after construction, holds no run state and needs no scratch: evaluation runs the
/// tape on the caller's stack and allocates nothing.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/loading/expression.h"
#include "engine/model/expr_tape.h"
#include "engine/model/expr_taylor.h"

namespace blocks::cobot {

class UserCurve {
 public:
  /// Compiles `text` (attribute `attr`; n expressions). Messages name the attribute:
  /// `required` is the message for an empty text, `count` says what the n expressions are
  /// ("X, Y and l_u theta components"). Throws engine::ParameterError.
  UserCurve(const std::string& attr, const std::string& text, int n, const std::string& required,
            const std::string& count, const engine::ExpressionScope* params);

  int size() const { return n_; }
  const std::string& text() const { return text_; }

  /// The n components with their first K - 1 derivatives at s; `decisions` as in
  /// evaluate_taylor (the branch signature).
  template <int K>
  void eval(double s, engine::Taylor<K>* out, std::uint64_t* decisions = nullptr) const {
    const engine::Taylor<K> x = engine::Taylor<K>::variable(s);
    engine::evaluate_taylor<K>(tape_, [&](int) { return x; }, out, n_, decisions);
  }
  /// Value, first and second derivative of every component at s (n-vectors).
  void eval2(double s, double* f, double* d1, double* d2) const;
  /// The branch signature at s.
  std::uint64_t signature(double s) const;

  struct Joint {
    double s_left = 0.0, s_right = 0.0;  ///< the two sides, adjacent doubles (or nearly)
    Eigen::VectorXd f_left, f_right;     ///< the values there
    Eigen::VectorXd d_left, d_right;     ///< the first derivatives there
  };
  /// The joints in [from, to]: every interval of a grid of `points` points whose ends have
  /// different signatures, narrowed by bisection to two adjacent doubles; and every interval
  /// without a decision whose first derivative (or value) changes by more than
  /// 4 (h max|f''| + h^2 max|f'''|) (resp. 4 (h max|f'| + h^2 max|f''|)) at its ends allow,
  /// narrowed by bisection to the half that keeps that excess: a kink without a decision
  /// (sqrt(s^2) at 0, hypot(s - 1, 0) at 1) keeps it at every scale, a smooth but undersampled
  /// piece loses it and is not reported. Two joints within one grid interval are found as one.
  /// Telling a gap, a kink or a jump of a higher derivative only apart is the caller's.
  std::vector<Joint> joints(double from, double to, int points) const;

 private:
  int n_ = 0;
  std::string text_;
  engine::ExprTape tape_;
};

}  // namespace blocks::cobot

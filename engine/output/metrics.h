#pragma once
/// Run metrics: a scalar summary of a run's Log (engine/running/simulation.h), written as a small
/// expression, parsed once and evaluated any number of times. Used by `blocksim sweep --metric`,
/// the Python `blocksim.sweep(metrics=...)` and the conformance report's facts.
///
///   auto m = engine::Metric::parse("max(abs(phidot1)) * 1000");
///   double v = m.evaluate(result.log);        // over the kept rows of the log
///
/// Language
///   numbers        2, 0.5, 1e-3
///   columns        identifiers [A-Za-z_][A-Za-z0-9_.]* (l1, phidot1, t) or a double-quoted
///                  name for any other column ("R[1][2]")
///   operators      + - * / ^ (power, right-associative, binds tighter than unary minus:
///                  -x^2 = -(x^2)), unary minus, parentheses
///   element-wise   abs sqrt exp log sin cos tan (one argument), atan2(y, x)
///   reductions     over the rows, each gives a scalar:
///     final(e)       e at the last row          initial(e)   e at the first row
///     max(e) min(e)  largest / smallest e (NaN if any row is NaN)
///     mean(e)        arithmetic mean over the rows (rows are equally spaced in t)
///     rms(e)         sqrt(mean(e^2))
///     integral(e)    trapezoid rule in t (0 for a single row)
///     at(T, e)       e linearly interpolated at time T; an error outside the logged span
///     cross(x, x0, e)  e interpolated where x first reaches x0: the first row where x == x0,
///                  else the first pair of rows over which x - x0 changes sign; NaN if never
///     settle(e, tol) the earliest logged time after which |e| <= tol at every later row
///                  (t of the first row if all rows do); NaN if |e| > tol at the last row
///   Arithmetic on reduced scalars is allowed (max(abs(e))*1000, final(x) - initial(x)); a
///   column expression mixed with a scalar is applied row by row (l1 - final(l1)). The whole
///   metric, T of at(), x0 of cross() and tol of settle() must be scalars (checked by parse()).
///   An identifier followed by '(' is a function; otherwise it is a column (a column may be
///   called "max").
///
/// Thread-safety: a Metric is immutable after parse(); evaluate() is const and keeps no state,
/// so one Metric may be evaluated on many threads at once (each over its own or a shared Log).
///
/// Errors are MetricError, always naming the metric text:
///   metric "max(abs(phidot9))": unknown column 'phidot9' (did you mean 'phidot1'?)
///   metric "max(x,,)" at character 7: expected an expression, found ','
///   metric "-----...---x" at character 257: the expression nests deeper than 256 levels (...)

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/running/simulation.h"

namespace engine {

/// Deepest metric accepted: levels of operators, function calls and parentheses (a sum of n
/// terms is n - 1 levels deep). Deeper is a MetricError at parse().
inline constexpr int kMaxMetricDepth = 256;

/// A located metric error (parse position, unknown column with a suggestion, time outside the
/// log, empty log).
class MetricError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A scalar over the kept rows of a run's Log, parsed once, evaluated any number of times
/// (const, thread-safe: no state kept between evaluations).
class Metric {
 public:
  struct Node;  ///< the parsed expression (metrics.cpp)

  static Metric parse(std::string_view text);  ///< throws MetricError
  /// The metric over `log`'s kept rows. Throws MetricError for an unknown column, a log without
  /// kept rows (empty, or streamed with Simulation::set_keep_log(false)), at() outside the
  /// logged time span, a negative settle() tolerance.
  double evaluate(const Log& log) const;
  const std::string& text() const { return text_; }
  /// The log columns it reads, in order of first appearance, each once ("t" included when a
  /// reduction needs time: integral, at, settle, cross's interpolation does not).
  std::vector<std::string> columns() const;

 private:
  std::string text_;
  std::shared_ptr<const Node> root_;
};

}  // namespace engine

/// The interface note (metric_api.md) names these blocksim::engine::Metric / MetricError.
namespace blocksim {
namespace engine = ::engine;
}  // namespace blocksim

// Run metrics (engine/output/metrics.h) over a synthetic log whose every value is known in closed
// form: t = 0..1 step 0.25, x = t^2, y = 1 - 2t, "R[1][2]" = 3, e a decaying alternating error.
// Values computed by hand in the comments; tolerance kRoundoff (a few floating-point
// operations on short decimals).

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/output/metrics.h"
#include "tests/support/tolerances.h"

namespace {

engine::Log synthetic_log() {
  engine::Log log;
  log.columns = {"t", "x", "y", "R[1][2]", "e", "phidot1"};
  const double e[] = {0.5, -0.2, 0.05, -0.01, 0.002};
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.25 * k;
    for (double v : {t, t * t, 1.0 - 2.0 * t, 3.0, e[k], 0.1 * k}) log.data.push_back(v);
  }
  return log;
}

double eval(const std::string& text) { return engine::Metric::parse(text).evaluate(synthetic_log()); }

}  // namespace

TEST_CASE("metrics: reductions over the rows, computed by hand") {
  const tests::Tol tol = tests::kRoundoff;
  CHECK_NEAR(eval("final(x)"), 1.0, tol);
  CHECK_NEAR(eval("initial(y)"), 1.0, tol);
  CHECK_NEAR(eval("max(abs(y))"), 1.0, tol);
  CHECK_NEAR(eval("min(y)"), -1.0, tol);
  CHECK_NEAR(eval("max(x)"), 1.0, tol);
  CHECK_NEAR(eval("min(x)"), 0.0, tol);
  // mean(x) = (0 + 0.0625 + 0.25 + 0.5625 + 1) / 5 = 0.375
  CHECK_NEAR(eval("mean(x)"), 0.375, tol);
  // rms(y) = sqrt((1 + 0.25 + 0 + 0.25 + 1) / 5) = sqrt(0.5)
  CHECK_NEAR(eval("rms(y)"), std::sqrt(0.5), tol);
  // trapezoid, h = 0.25: 0.25 * (0/2 + 0.0625 + 0.25 + 0.5625 + 1/2) = 0.34375
  CHECK_NEAR(eval("integral(x)"), 0.34375, tol);
  CHECK_NEAR(eval("integral(y)"), 0.0, tol);  // odd about t = 0.5
  CHECK_NEAR(eval("integral(\"R[1][2]\")"), 3.0, tol);
}

TEST_CASE("metrics: at() interpolates linearly, exact at rows and at both ends") {
  const tests::Tol tol = tests::kRoundoff;
  // between t = 0.5 (x = 0.25) and t = 0.75 (x = 0.5625): 0.25 + 0.4 * 0.3125 = 0.375
  CHECK_NEAR(eval("at(0.6, x)"), 0.375, tol);
  CHECK_NEAR(eval("at(0.5, x)"), 0.25, tol);
  CHECK_NEAR(eval("at(0, y)"), 1.0, tol);
  CHECK_NEAR(eval("at(1, y)"), -1.0, tol);
  CHECK_NEAR(eval("at(final(t) / 2, y)"), 0.0, tol);  // T may be a scalar expression
}

TEST_CASE("metrics: cross() finds the first crossing, NaN if never") {
  const tests::Tol tol = tests::kRoundoff;
  // y = 0.5 at t = 0.25 and 0 at t = 0.5: y = 0.25 half way, t = 0.375
  CHECK_NEAR(eval("cross(y, 0.25, t)"), 0.375, tol);
  CHECK_NEAR(eval("cross(y, 0, x)"), 0.25, tol);  // y == 0 exactly at t = 0.5, x = 0.25
  // x = t^2 reaches 0.5 between t = 0.5 (0.25) and 0.75 (0.5625): f = 0.8, t = 0.7
  CHECK_NEAR(eval("cross(x, 0.5, t)"), 0.7, tol);
  CHECK(std::isnan(eval("cross(x, 2, t)")));
}

TEST_CASE("metrics: settle() is the earliest time after which |e| <= tol") {
  const tests::Tol tol = tests::kRoundoff;
  // |e| = 0.5 0.2 0.05 0.01 0.002: the last row above 0.06 is t = 0.25, so t = 0.5
  CHECK_NEAR(eval("settle(e, 0.06)"), 0.5, tol);
  CHECK_NEAR(eval("settle(e, 0.01)"), 0.75, tol);  // <= is inclusive
  CHECK_NEAR(eval("settle(e, 1)"), 0.0, tol);
  CHECK(std::isnan(eval("settle(e, 0.001)")));  // the last row is outside
}

TEST_CASE("metrics: arithmetic, precedence and element-wise functions") {
  const tests::Tol tol = tests::kRoundoff;
  CHECK_NEAR(eval("max(abs(y))*1000"), 1000.0, tol);
  CHECK_NEAR(eval("final(x) - initial(x)"), 1.0, tol);
  CHECK_NEAR(eval("-2^2"), -4.0, tol);    // ^ binds tighter than unary minus
  CHECK_NEAR(eval("2^3^2"), 512.0, tol);  // right-associative
  CHECK_NEAR(eval("2^-1"), 0.5, tol);
  CHECK_NEAR(eval("(1 + 2) * 3 - 4 / 8"), 8.5, tol);
  CHECK_NEAR(eval("1e-3 * 2E2"), 0.2, tol);
  CHECK_NEAR(eval("min(x - final(x))"), -1.0, tol);  // column minus scalar, row by row
  CHECK_NEAR(eval("final(atan2(y, \"R[1][2]\"))"), std::atan2(-1.0, 3.0), tol);
  CHECK_NEAR(eval("final(sqrt(x) + exp(log(x + 1)) + sin(y) + cos(y) + tan(y))"),
             1.0 + 2.0 + std::sin(-1.0) + std::cos(-1.0) + std::tan(-1.0), tol);
  CHECK_NEAR(eval("max(2 * phidot1)"), 0.8, tol);
}

TEST_CASE("metrics: columns() lists what the metric reads, once each") {
  const auto m = engine::Metric::parse("integral(x) + max(\"R[1][2]\") - final(x)");
  CHECK(m.columns() == std::vector<std::string>{"t", "x", "R[1][2]"});
  CHECK(engine::Metric::parse("max(y)").columns() == std::vector<std::string>{"y"});
  CHECK(m.text() == "integral(x) + max(\"R[1][2]\") - final(x)");
}

TEST_CASE("metrics: parse errors name the metric and the character") {
  using engine::Metric;
  using engine::MetricError;
  CHECK_THROWS_WITH_AS(Metric::parse("max(x,,)"),
                       "metric \"max(x,,)\" at character 7: expected an expression, found ','",
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("max(x"),
                       "metric \"max(x\" at character 6: expected ',' or ')', found the end",
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("(final(x)"),
                       doctest::Contains("at character 10: expected ')', found the end"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("fnal(x)"),
                       doctest::Contains("at character 1: unknown function 'fnal' (did you mean "
                                         "'final'?)"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("max(x, y)"),
                       doctest::Contains("at character 1: max() takes 1 argument, got 2"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("at(1)"), doctest::Contains("at() takes 2 arguments, got 1"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("final(x) 2"),
                       doctest::Contains("at character 10: expected an operator or the end"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("final(2x)"),
                       doctest::Contains("at character 8: expected an operator after the number"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("final(\"R[1]"),
                       doctest::Contains("at character 7: unterminated quoted column name"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("final(x) $"), doctest::Contains("found '$'"), MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("  "), "metric \"  \": empty metric", MetricError);
}

TEST_CASE("metrics: a metric must be a scalar, as must T, x0 and tol") {
  using engine::Metric;
  using engine::MetricError;
  CHECK_THROWS_WITH_AS(Metric::parse("abs(x) + 1"),
                       doctest::Contains("is a column expression, not a scalar"), MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("at(t, x)"),
                       doctest::Contains("at character 4: at(): the time T must be a scalar"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("cross(x, y, t)"),
                       doctest::Contains("at character 10: cross(): the level x0 must be a scalar"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("settle(e, e)"),
                       doctest::Contains("settle(): the tolerance tol must be a scalar"),
                       MetricError);
}

TEST_CASE("metrics: evaluation errors: unknown column, time outside the log, empty log") {
  using engine::Metric;
  using engine::MetricError;
  const engine::Log log = synthetic_log();
  CHECK_THROWS_WITH_AS(Metric::parse("max(abs(phidot9))").evaluate(log),
                       "metric \"max(abs(phidot9))\": unknown column 'phidot9' (did you mean "
                       "'phidot1'?)",
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("final(zzzzzz)").evaluate(log),
                       doctest::Contains("unknown column 'zzzzzz' (columns: t, x, y, R[1][2]"),
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("at(1.5, x)").evaluate(log),
                       "metric \"at(1.5, x)\": at(1.5, ...): the time is outside the logged span "
                       "[0, 1] s",
                       MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("at(-0.1, x)").evaluate(log),
                       doctest::Contains("outside the logged span"), MetricError);
  CHECK_THROWS_WITH_AS(Metric::parse("settle(e, -1)").evaluate(log),
                       doctest::Contains("settle(..., tol): tol must be >= 0, got -1"),
                       MetricError);

  engine::Log empty;
  empty.columns = {"t", "x"};
  CHECK_THROWS_WITH_AS(Metric::parse("final(x)").evaluate(empty),
                       "metric \"final(x)\": the log has no rows", MetricError);
  engine::Log streamed = empty;
  streamed.rows_not_kept = 5;
  CHECK_THROWS_WITH_AS(Metric::parse("final(x)").evaluate(streamed),
                       doctest::Contains("not kept in memory"), MetricError);
}

TEST_CASE("metrics: one parsed metric evaluates over different logs, keeping no state") {
  const auto m = engine::Metric::parse("final(x) + integral(x)");
  engine::Log a = synthetic_log();
  engine::Log b;
  b.columns = {"t", "x"};
  b.data = {0.0, 2.0, 2.0, 2.0};  // x = 2 on [0, 2]: final 2 + integral 4
  CHECK_NEAR(m.evaluate(a), 1.34375, tests::kRoundoff);
  CHECK_NEAR(m.evaluate(b), 6.0, tests::kRoundoff);
  CHECK_NEAR(m.evaluate(a), 1.34375, tests::kRoundoff);
}

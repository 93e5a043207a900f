// The expression language's constants: pi and e, and muparser's own names for them, _pi and
// _e, are the correctly rounded doubles (std::numbers), in parameter expressions and in Fcn
// blocks alike. Compared exactly: a constant is one double.

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "engine/loading/expression.h"
#include "tests/support/run_diagram.h"

TEST_CASE("the expression constants _pi, pi, _e and e are the doubles closest to pi and e") {
  engine::ExpressionScope scope;
  const auto value = [&](const char* text) { return scope.evaluate(text)(0, 0); };
  CHECK(value("pi") == std::numbers::pi);
  CHECK(value("_pi") == std::numbers::pi);
  CHECK(value("e") == std::numbers::e);
  CHECK(value("_e") == std::numbers::e);
  CHECK(value("_pi") == M_PI);
  CHECK(value("_e") == M_E);
  CHECK(value("2*_pi") == 2.0 * std::numbers::pi);  // through muparser, not the fast path
  // The same names in a Fcn block and in a parameter, in a diagram.
  const auto run = tests::run_text(R"(
    <diagram name="c" t_end="1" output_step="1" solver="rk4" step="1">
      <param name="p" value="_pi"/>
      <block id="f" type="Fcn" inputs="1" expr="_pi + 0*u"/>
      <block id="g" type="Fcn" inputs="1" expr="pi + 0*u"/>
      <block id="h" type="Fcn" inputs="1" expr="_e + 0*u"/>
      <block id="c" type="Constant" value="p"/>
      <connect from="c.out" to="f.in"/>
      <connect from="c.out" to="g.in"/>
      <connect from="c.out" to="h.in"/>
      <log signal="f.out" name="f"/>
      <log signal="g.out" name="g"/>
      <log signal="h.out" name="h"/>
      <log signal="c.out" name="p"/>
    </diagram>)");
  REQUIRE(run.result.completed);
  for (const char* col : {"f", "g", "p"}) {
    CAPTURE(col);
    CHECK(run.col(col)[0] == std::numbers::pi);
  }
  CHECK(run.col("h")[0] == std::numbers::e);
}

// Tests of engine/expression: scalar expressions (muparser), bracket literals, formatting.

#include "engine/loading/expression.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <doctest/doctest.h>

namespace {

using engine::ExpressionError;
using engine::Value;

engine::ExpressionScope scope_with_names() {
  engine::ExpressionScope s;
  s.set("a", 2.0);
  s.set("b", 5.0);
  s.set("v", Value(Eigen::Vector3d(1, 2, 3)));
  Eigen::MatrixXd r(1, 2);
  r << 7, 8;
  s.set("r", r);
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  s.set("M", m);
  return s;
}

Value col(std::initializer_list<double> xs) {
  Value v(static_cast<Eigen::Index>(xs.size()), 1);
  Eigen::Index i = 0;
  for (double x : xs) v(i++, 0) = x;
  return v;
}

}  // namespace

TEST_CASE("expression: scalars over names, operators and constants") {
  const auto s = scope_with_names();
  CHECK(s.evaluate_scalar("a*(1-b^2)") == 2.0 * (1 - 25));
  CHECK(s.evaluate_scalar("-a^2") == -4.0);
  CHECK(s.evaluate_scalar("2^-1") == 0.5);
  CHECK(s.evaluate_scalar("pi") == std::numbers::pi);
  CHECK(s.evaluate_scalar("e") == std::numbers::e);
  CHECK(s.evaluate_scalar("-pi/6") == -std::numbers::pi / 6);
  CHECK(s.evaluate_scalar("1e-3") == 1e-3);
  CHECK(s.evaluate_scalar("a > 1 ? 10 : 20") == 10.0);
  CHECK(s.evaluate_scalar("  b  ") == 5.0);
}

TEST_CASE("expression: built-in and added functions") {
  const engine::ExpressionScope s;
  CHECK(s.evaluate_scalar("sqrt(16)") == 4.0);
  CHECK(s.evaluate_scalar("min(3, 1, 2)") == 1.0);
  CHECK(s.evaluate_scalar("atan2(1, -1)") == std::atan2(1.0, -1.0));
  CHECK(s.evaluate_scalar("floor(-2.5)") == -3.0);
  CHECK(s.evaluate_scalar("ceil(2.1)") == 3.0);
  CHECK(s.evaluate_scalar("fmod(7, 3)") == 1.0);
  CHECK(s.evaluate_scalar("pow(2, 10)") == 1024.0);
  CHECK(s.evaluate_scalar("hypot(3, 4)") == 5.0);
  CHECK(s.evaluate_scalar("cos(pi)") == -1.0);
}

TEST_CASE("expression: scope set, find and names") {
  engine::ExpressionScope s;
  CHECK(s.names() == std::vector<std::string>{"e", "pi"});
  s.set("mu", 1.5);
  REQUIRE(s.find("mu") != nullptr);
  CHECK((*s.find("mu"))(0, 0) == 1.5);
  CHECK(s.find("nu") == nullptr);
  s.set("mu", 2.5);  // replaces
  CHECK(s.evaluate_scalar("mu") == 2.5);
}

TEST_CASE("expression: a bare vector or matrix name returns it") {
  const auto s = scope_with_names();
  CHECK(s.evaluate("v") == col({1, 2, 3}));
  CHECK(s.evaluate(" M ").rows() == 2);
  CHECK(s.evaluate("M")(1, 0) == 3.0);
}

TEST_CASE("expression: row literals are column vectors - ' -' separates matrix rows") {
  const auto s = scope_with_names();
  CHECK(s.evaluate("[1 2 3]") == col({1, 2, 3}));
  CHECK(s.evaluate("[1, 2, 3]") == col({1, 2, 3}));
  CHECK(s.evaluate("[1,2 ,3]") == col({1, 2, 3}));
  CHECK(s.evaluate("[ a  b ]") == col({2, 5}));
  CHECK(s.evaluate("[1; 2; 3]") == col({1, 2, 3}));
  CHECK(s.evaluate("[7]") == col({7}));
  CHECK(s.evaluate("[]").size() == 0);
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  CHECK(s.evaluate("[1 2 3; 4 5 6]") == m);
  CHECK(s.evaluate("[1, 2, 3; 4, 5, 6;]") == m);  // a trailing ';' adds no row
}

TEST_CASE("expression: MATLAB-style element splitting inside brackets") {
  const auto s = scope_with_names();
  CHECK(s.evaluate("[a - b]") == col({-3}));    // binary: blanks on both sides
  CHECK(s.evaluate("[a -b]") == col({2, -5}));  // unary: blank before, none after
  CHECK(s.evaluate("[a- b]") == col({-3}));     // operator ends the element: continues
  CHECK(s.evaluate("[a + b]") == col({7}));
  CHECK(s.evaluate("[a +b]") == col({2, 5}));
  CHECK(s.evaluate("[a * b]") == col({10}));  // '*' can only be binary
  CHECK(s.evaluate("[a *b]") == col({10}));
  CHECK(s.evaluate("[a ^ 2 b]") == col({4, 5}));
  CHECK(s.evaluate("[a * -b]") == col({-10}));
  CHECK(s.evaluate("[1 -2 + 3]") == col({1, 1}));
  CHECK(s.evaluate("[(a -b) 1]") == col({-3, 1}));            // parentheses hold one element
  CHECK(s.evaluate("[min(a, b) max(a, b)]") == col({2, 5}));  // commas inside calls
  CHECK(s.evaluate("[sin(0) cos(0)]") == col({0, 1}));
  CHECK(s.evaluate("[-pi/6, pi/6]") == col({-std::numbers::pi / 6, std::numbers::pi / 6}));
}

TEST_CASE("expression: vector names inside literals concatenate") {
  const auto s = scope_with_names();
  CHECK(s.evaluate("[v 4]") == col({1, 2, 3, 4}));
  CHECK(s.evaluate("[0, v]") == col({0, 1, 2, 3}));
  CHECK(s.evaluate("[r v]") == col({7, 8, 1, 2, 3}));  // a row-vector name too
  CHECK(s.evaluate("[[1 2] 3]") == col({1, 2, 3}));    // nested literal
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 7, 8, 0;
  CHECK(s.evaluate("[v; r 0]") == m);
}

TEST_CASE("expression: errors name the expression and the problem") {
  const auto s = scope_with_names();
  engine::ExpressionScope mu_scope;
  mu_scope.set("mu", 1.0);
  CHECK_THROWS_WITH_AS(mu_scope.evaluate("mu*(1-"),
                       "in 'mu*(1-': Unexpected end of expression at position 6", ExpressionError);
  CHECK_THROWS_WITH_AS(mu_scope.evaluate("muu"), "in 'muu': unknown name 'muu' (known: mu, pi, e)",
                       ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("foo(1)"), "in 'foo(1)': unknown function 'foo'",
                       ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("2*v"),
                       "in '2*v': 'v' is 3x1; only scalar names can be used in an expression",
                       ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("1+)"), doctest::Contains("in '1+)': Unexpected parenthesis"),
                       ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate(""), "in '': empty expression", ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("1, 2"), doctest::Contains("one value expected"),
                       ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("sqrt(-1)"), "in 'sqrt(-1)': result is NaN", ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate_scalar("v"), "in 'v': expected a scalar, got 3x1",
                       ExpressionError);
}

TEST_CASE("expression: literal errors") {
  const auto s = scope_with_names();
  CHECK_THROWS_WITH_AS(s.evaluate("[1 2; 3]"),
                       "in '[1 2; 3]': row 2 has 1 element, row 1 has 2 elements", ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("[1 2"), "in '[1 2': missing ']'", ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("[1 2] * 2"),
                       "in '[1 2] * 2': unexpected text after ']' at position 5", ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("[1 a*]"),
                       doctest::Contains("in '[1 a*]': element 2 'a*': Unexpected end of "
                                         "expression"),
                       ExpressionError);
  CHECK_THROWS_WITH_AS(s.evaluate("[M 1]"),
                       "in '[M 1]': element 1 'M' is 2x2; only scalars and vectors can be "
                       "concatenated",
                       ExpressionError);
}

TEST_CASE("expression: format_value prints shortest round-trip numbers") {
  CHECK(engine::format_value(Value::Constant(1, 1, 2.0)) == "2");
  CHECK(engine::format_value(col({1, 2, 3})) == "[1 2 3]");
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  CHECK(engine::format_value(m) == "[1 2; 3 4]");
  CHECK(engine::format_value(Value::Constant(1, 1, 0.1)) == "0.1");
  CHECK(engine::format_value(Value::Constant(1, 1, 100000.0)) == "100000");
  CHECK(engine::format_value(Value::Constant(1, 1, 1e-8)) == "1e-8");
  CHECK(engine::format_value(Value::Constant(1, 1, 1e20)) == "1e20");
  CHECK(engine::format_value(Value::Constant(1, 1, -0.5)) == "-0.5");
  const double third = 1.0 / 3.0;
  const std::string t = engine::format_value(Value::Constant(1, 1, third));
  CHECK(std::stod(t) == third);  // round trip
  CHECK(engine::format_value(Value(0, 1)) == "[]");
}

TEST_CASE("expression: is_identifier") {
  CHECK(engine::is_identifier("mu"));
  CHECK(engine::is_identifier("_x1"));
  CHECK(engine::is_identifier("tau_d"));
  CHECK_FALSE(engine::is_identifier(""));
  CHECK_FALSE(engine::is_identifier("1x"));
  CHECK_FALSE(engine::is_identifier("a.b"));
  CHECK_FALSE(engine::is_identifier("a-b"));
}

TEST_CASE("ExpressionParser: one parser serves many scopes, and no scope's names or old values leak "
          "into another's evaluation") {
  engine::ExpressionParser parser;  // as the loader owns one per load
  engine::ExpressionScope a(&parser), b(&parser);
  a.set("k", 3.0);
  CHECK(a.evaluate_scalar("k*2") == 6.0);
  // b has no k: the constant the parser defined for a must be gone.
  CHECK_THROWS_WITH_AS(b.evaluate_scalar("k*2"), doctest::Contains("unknown name 'k'"),
                       ExpressionError);
  b.set("k", 5.0);
  CHECK(b.evaluate_scalar("k*2") == 10.0);
  a.set("k", 4.0);  // a new value after an evaluation is the one used
  CHECK(a.evaluate_scalar("k*2") == 8.0);
  const engine::ExpressionScope c = a;  // copies evaluate with the same parser
  CHECK(c.evaluate_scalar("k") == 4.0);
  // muparser's own constants stay defined after the shared parser cleared its constants, with
  // the value a fresh parser gives (muparser's _pi is its own literal, 3.141592653589)
  CHECK(c.evaluate_scalar("_pi") == engine::ExpressionScope().evaluate_scalar("_pi"));
  CHECK(c.evaluate_scalar("_pi") == doctest::Approx(std::numbers::pi).epsilon(1e-12));
  // Without a parser, each evaluation makes its own: same values.
  engine::ExpressionScope d;
  d.set("k", 4.0);
  CHECK(d.evaluate_scalar("k*2") == 8.0);
}

TEST_CASE(
    "ExpressionParser: a text evaluated again gives the value its names have now (the "
    "parser remembers results by text and by the values of the names the text uses)") {
  engine::ExpressionParser parser;
  engine::ExpressionScope s(&parser);
  // 200 values of `a` through the same two texts, and 70 texts besides: the 64 remembered
  // results are replaced many times over; each result must be that of the current `a`.
  for (int i = 0; i < 200; ++i) {
    s.set("a", static_cast<double>(i));
    CHECK(s.evaluate_scalar("-a") == -i);
    CHECK(s.evaluate_scalar("a+" + std::to_string(i % 70)) == i + i % 70);
  }
  Value v(2, 1);
  v << 1.0, 2.0;
  s.set("a", v);  // a vector is no muparser constant: the text fails, as without the memory
  CHECK_THROWS_WITH_AS(s.evaluate_scalar("-a"), doctest::Contains("only scalar names"),
                       ExpressionError);
  s.set("a", 1.5);
  CHECK(s.evaluate_scalar("-a") == -1.5);
  // 0 and -0 are equal but different values here: the remembered result is by the bits.
  s.set("z", 0.0);
  CHECK(s.evaluate_scalar("1/z") == std::numeric_limits<double>::infinity());
  s.set("z", -0.0);
  CHECK(s.evaluate_scalar("1/z") == -std::numeric_limits<double>::infinity());
  // Another scope on the same parser without `z`: unknown, not the remembered -inf.
  engine::ExpressionScope t(&parser);
  CHECK_THROWS_WITH_AS(t.evaluate_scalar("1/z"), doctest::Contains("unknown name 'z'"),
                       ExpressionError);
}

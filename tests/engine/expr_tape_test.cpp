// ExprTape (engine/model/expr_tape.h): muparser's bytecode run by our own loop must give muparser's
// results to the last bit. Random expressions over three variables (operators, comparisons,
// logic, "?:", powers muparser fuses and powers it does not, one- to five-argument and
// variable-argument functions, comma-separated results) are evaluated by muparser itself and
// by the tape, at random points including zeros, negatives and huge values; every result is
// compared bit for bit (memcmp: signed zeros count; any two NaNs are equal, see same_value).
// Then the Fcn block:
// the tape is what it runs, its logged output equals muparser's evaluation of the logged
// inputs, and an expression that is not a tape still runs (on the parser).

#include <cmath>
#include <cstring>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "blocks/math/fcn.h"
#include "engine/loading/muparser_support.h"
#include "tests/support/run_diagram.h"

namespace {

// A random expression of depth <= d over u1, u2, u3 (and constants).
struct ExprGen {
  std::mt19937 rng;
  explicit ExprGen(unsigned seed) : rng(seed) {}
  int pick(int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); }
  std::string leaf() {
    static const char* const kLeaves[] = {"u1", "u2", "u3", "2", "0.5", "-1.25", "3", "1e-3"};
    return kLeaves[pick(8)];
  }
  std::string gen(int d) {
    if (d == 0 || pick(5) == 0)
      return leaf();
    const std::string a = gen(d - 1), b = gen(d - 1);
    switch (pick(20)) {
      case 0:
        return "(" + a + "+" + b + ")";
      case 1:
        return "(" + a + "-" + b + ")";
      case 2:
        return a + "*" + b;
      case 3:
        return "(" + a + ")/(" + b + ")";
      case 4:
        return "(" + a + ")^2";
      case 5:
        return leaf() + "^" + std::to_string(2 + pick(3));  // VARPOW2..4 when a variable
      case 6:
        return "(" + a + ")^" + (pick(2) ? "1.5" : "(" + b + ")");
      case 7:
        return "-(" + a + ")";
      case 8:
        return std::string(pick(2) ? "sin" : "cos") + "(" + a + ")";
      case 9:
        return std::string(pick(2) ? "exp" : "sqrt") + "(" + a + ")";
      case 10:
        return "atan2(" + a + "," + b + ")";
      case 11:
        return "fmod(" + a + "," + b + ")";
      case 12:
        return std::string(pick(2) ? "min" : "max") + "(" + a + "," + b + "," + leaf() + ")";
      case 13:
        return "sum(" + a + "," + b + ")";
      case 14:
        return "(" + a + (pick(2) ? "<" : ">=") + b + ")";
      case 15:
        return "(" + a + (pick(2) ? "&&" : "||") + b + ")";
      case 16:
        return "(" + a + ">" + b + " ? " + a + " : " + b + ")";
      case 17:
        return "abs(" + a + ")*" + leaf();
      case 18:
        return "floor(" + a + ")+ceil(" + b + ")";
      default:
        return "hypot(" + a + "," + b + ")";
    }
  }
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Equal bits, except that any two NaNs are equal: which NaN a + b returns when both are NaN
// (its sign and payload) is not fixed by C++, since a compiler may commute the operands (clang
// does, GCC and Debian's muparser build do not), and the CSV writes every NaN as "nan".
bool same_value(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || same_bits(a, b);
}

}  // namespace

TEST_CASE("ExprTape equals muparser to the last bit on random expressions and points") {
  ExprGen g(20261221);
  std::mt19937 prng(7);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  const double specials[] = {0.0, -0.0, 1.0, -1.0, 1e300, -1e-300, 2.0};
  int tapes = 0, results = 0, expressions = 0;
  for (int e = 0; e < 400; ++e) {
    std::string text = g.gen(4);
    if (e % 5 == 0)
      text += ", " + g.gen(3);  // two results
    double vars[3] = {0.0, 0.0, 0.0};
    mu::Parser p;
    engine::mup::define_functions(p);
    p.DefineVar("u1", &vars[0]);
    p.DefineVar("u2", &vars[1]);
    p.DefineVar("u3", &vars[2]);
    p.SetExpr(text);
    int m = 0;
    try {
      p.Eval(m);
    } catch (const mu::Parser::exception_type&) {
      continue;  // e.g. a generated "--" muparser rejects: nothing to compare
    }
    ++expressions;
    const auto tape = engine::mup::tape_of(p, vars, 3, m);
    if (!tape)
      continue;
    ++tapes;
    REQUIRE(tape->results == m);
    for (int k = 0; k < 25; ++k) {
      for (double& v : vars) v = (k % 4 == 3) ? specials[prng() % 7] : uni(prng);
      int n = 0;
      const double* want = p.Eval(n);
      REQUIRE(n == m);
      std::vector<double> got(static_cast<std::size_t>(m));
      engine::evaluate(
          *tape, [&](int i) { return vars[i]; }, got.data(), m);
      for (int r = 0; r < m; ++r) {
        ++results;
        INFO("expr: " << text << "  u = " << vars[0] << ", " << vars[1] << ", " << vars[2]);
        CHECK(same_value(got[r], want[r]));
      }
    }
  }
  // Every generated expression muparser accepts is a tape (none assigns or uses strings).
  CHECK(expressions > 300);
  CHECK(tapes == expressions);
  CHECK(results > 7000);
}

TEST_CASE("ExprTape: assignments and callbacks with user data are not tapes") {
  double vars[2] = {0.0, 0.0};
  mu::Parser p;
  p.DefineVar("u1", &vars[0]);
  p.DefineVar("u2", &vars[1]);
  p.SetExpr("u1 = 2*u2, u1 + 1");
  int m = 0;
  p.Eval(m);
  CHECK_FALSE(engine::mup::tape_of(p, vars, 2, m).has_value());
  // A variable outside the numbered array is refused too.
  p.SetExpr("u1 + u2");
  p.Eval(m);
  CHECK_FALSE(engine::mup::tape_of(p, vars, 1, m).has_value());
  CHECK(engine::mup::tape_of(p, vars, 2, m).has_value());
}

TEST_CASE("ExprTape: a push and an operator fuse, and '?:' keeps its jumps") {
  double vars[2] = {0.0, 0.0};
  mu::Parser p;
  p.DefineVar("u1", &vars[0]);
  p.DefineVar("u2", &vars[1]);
  p.SetExpr("(u1 + 1) * u2 - u1");  // VAR VAL ADD VAR MUL VAR SUB -> VAR ADDVAL MULVAR SUBVAR
  int m = 0;
  p.Eval(m);
  auto tape = engine::mup::tape_of(p, vars, 2, m);
  REQUIRE(tape.has_value());
  CHECK(tape->tokens.size() == 4);  // three fused tokens and the end
  p.SetExpr("u1 > 0 ? u1 * 2 : u2 - 1");
  p.Eval(m);
  tape = engine::mup::tape_of(p, vars, 2, m);
  REQUIRE(tape.has_value());
  for (const double u1 : {-1.0, 0.0, 3.0}) {
    vars[0] = u1;
    vars[1] = 5.0;
    double y = 0.0;
    engine::evaluate(
        *tape, [&](int i) { return vars[i]; }, &y, 1);
    CHECK(y == (u1 > 0 ? u1 * 2 : 4.0));
  }
}

TEST_CASE(
    "Fcn runs its expression as a tape: the logged output equals muparser at the logged inputs") {
  const auto run = tests::run_text(R"xml(
    <diagram name="vdp" t_end="3" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.05">
      <param name="mu" value="1.5"/>
      <block id="x1" type="Integrator" x0="2"/>
      <block id="x2" type="Integrator" x0="0"/>
      <block id="f"  type="Fcn" inputs="2" expr="mu*(1-u1^2)*u2-u1 + 0.1*sin(t)"/>
      <connect from="x2.out" to="x1.in"/>
      <connect from="x1.out" to="f.in1"/>
      <connect from="x2.out" to="f.in2"/>
      <connect from="f.out"  to="x2.in"/>
      <log signal="x1.out" name="x"/>
      <log signal="x2.out" name="v"/>
      <log signal="f.out" name="a"/>
    </diagram>)xml");
  REQUIRE(run.result.completed);
  const auto t = run.col("t"), x = run.col("x"), v = run.col("v"), a = run.col("a");
  double vars[3] = {0.0, 0.0, 0.0};
  mu::Parser p;
  engine::mup::define_functions(p);
  p.DefineVar("u1", &vars[0]);
  p.DefineVar("u2", &vars[1]);
  p.DefineVar("t", &vars[2]);
  p.DefineConst("mu", 1.5);
  p.SetExpr("mu*(1-u1^2)*u2-u1 + 0.1*sin(t)");
  REQUIRE(t.size() == 61);
  for (Eigen::Index r = 0; r < t.size(); ++r) {
    vars[0] = x[r];
    vars[1] = v[r];
    vars[2] = t[r];
    INFO("row " << r);
    CHECK(same_bits(a[r], p.Eval()));
  }
}

TEST_CASE("Fcn: an expression that is not a tape still runs, on its parser") {
  blocks::Fcn tape("f", 2, "u1*u2 + 1");
  blocks::Fcn parser("g", 2, "u1 = 2*u2, u1 + 1");
  CHECK(tape.uses_tape());
  CHECK(tape.kernel(engine::OutputPort{0}).op == engine::KernelOp::kExpr);
  CHECK_FALSE(parser.uses_tape());
  CHECK(parser.kernel(engine::OutputPort{0}).op == engine::KernelOp::kNone);
  const auto run = tests::run_text(R"(
    <diagram name="assign" t_end="1" output_step="0.5" solver="rk4" step="0.5">
      <block id="a" type="Constant" value="5"/>
      <block id="b" type="Constant" value="3"/>
      <block id="g" type="Fcn" inputs="2" expr="u1 = 2*u2, u1 + 1"/>
      <connect from="a.out" to="g.in1"/>
      <connect from="b.out" to="g.in2"/>
      <log signal="g.out" name="y"/>
    </diagram>)");
  REQUIRE(run.result.completed);
  CHECK(run.col("y[1]")[2] == 6.0);  // u1 = 2 * 3
  CHECK(run.col("y[2]")[2] == 7.0);  // the assigned u1 + 1
}

TEST_CASE("rewrite_indexing equals the regex replacement it hand-scans, on random texts") {
  // The oracle: the regex the scanner replaced (engine/loading/muparser_support.cpp).
  const std::regex indexed(R"(\b([A-Za-z_]\w*)\[\s*(\d+)\s*\])");
  std::mt19937 rng(42);
  // Pieces that form names, indices, spaces and near misses ("3u[1]", "a [1]", "u[x]").
  const char* const pieces[] = {"u1", "k", "_a", "3", "12", "[",   "]",      " ", "\t",
                                "+",  "*", ",",  "(", "x9", "[2]", "[ 10 ]", "__"};
  int rewritten = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string s;
    const int len = 1 + static_cast<int>(rng() % 12);
    for (int i = 0; i < len; ++i) s += pieces[rng() % std::size(pieces)];
    const std::string want = std::regex_replace(s, indexed, "$1__$2");
    const std::string got = engine::mup::rewrite_indexing(s);
    INFO("text: '" << s << "'");
    CHECK(got == want);
    rewritten += want != s;
  }
  CHECK(rewritten > 200);  // the texts exercise the replacement, not only the copy
  CHECK(engine::mup::rewrite_indexing("u1[2]*k[ 10 ] + 3u[1] + a [1]") ==
        "u1__2*k__10 + 3u[1] + a [1]");
}

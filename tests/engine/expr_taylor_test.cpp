// Taylor evaluation of an ExprTape (engine/model/expr_taylor.h): every function's rule against
// its closed-form first three derivatives, directly (f(s)) and through the chain rule
// (f(u(s)) with u = s^3/3 + 0.2 s); "?:" one-sided at a joint; the values equal evaluate()'s
// bit for bit on random expressions; a function without a rule is named.
//
// Tolerance of the closed-form comparisons: 1e-12 relative to max(1, |closed form|). The
// recurrences and the closed forms round differently (a few operations of relative error
// 1.1e-16 each, amplified by at most the condition of the closed form at these points, which
// stay away from poles and branch points), so the two agree to ~1e-14; a wrong rule (a sign,
// a factor, a missing term) is off by O(1e-2) or more.

#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/loading/muparser_support.h"
#include "engine/model/expr_taylor.h"

namespace {

using engine::Taylor;

struct Tape {
  double s = 0.0;
  mu::Parser p;
  engine::ExprTape tape;
  bool ok = false;
  explicit Tape(const std::string& expr, bool required = true) {
    engine::mup::define_functions(p);
    p.DefineVar("s", &s);
    p.SetExpr(expr);
    int n = 0;
    p.Eval(n);
    auto t = engine::mup::tape_of(p, &s, 1, n, true);
    if (required)
      REQUIRE_MESSAGE(t.has_value(), expr);
    ok = t.has_value();
    if (ok)
      tape = *t;
  }
  Taylor<4> at(double x) const {
    Taylor<4> y[1];
    engine::evaluate_taylor<4>(tape, [&](int) { return Taylor<4>::variable(x); }, y, 1);
    return y[0];
  }
};

void near(double got, double want, const std::string& what) {
  const double tol = 1e-12 * std::max(1.0, std::abs(want));
  CHECK_MESSAGE(std::abs(got - want) <= tol, what << ": got " << got << ", closed form " << want);
}

struct Case {
  std::string f;  // the expression, with x for the argument
  double x;       // the point
  std::function<void(double, double[4])> d;  // f, f', f'', f''' at x
};

// f with every standalone x (not a letter of a function name) replaced by (arg)
std::string with(const std::string& f, const std::string& arg) {
  std::string out;
  const auto letter = [&](std::size_t i) {
    return i < f.size() && std::isalpha(static_cast<unsigned char>(f[i]));
  };
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i] == 'x' && !letter(i + 1) && !(i > 0 && letter(i - 1)))
      out += "(" + arg + ")";
    else
      out += f[i];
  }
  return out;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> kCases = {
      {"sin(x)", 0.7, [](double x, double* d) { d[0] = std::sin(x), d[1] = std::cos(x), d[2] = -std::sin(x), d[3] = -std::cos(x); }},
      {"cos(x)", 0.7, [](double x, double* d) { d[0] = std::cos(x), d[1] = -std::sin(x), d[2] = -std::cos(x), d[3] = std::sin(x); }},
      {"tan(x)", 0.7, [](double x, double* d) { const double t = std::tan(x); d[0] = t, d[1] = 1 + t * t, d[2] = 2 * t * (1 + t * t), d[3] = (1 + t * t) * (2 + 6 * t * t); }},
      {"asin(x)", 0.4, [](double x, double* d) { const double q = 1 - x * x; d[0] = std::asin(x), d[1] = 1 / std::sqrt(q), d[2] = x / std::pow(q, 1.5), d[3] = (1 + 2 * x * x) / std::pow(q, 2.5); }},
      {"acos(x)", 0.4, [](double x, double* d) { const double q = 1 - x * x; d[0] = std::acos(x), d[1] = -1 / std::sqrt(q), d[2] = -x / std::pow(q, 1.5), d[3] = -(1 + 2 * x * x) / std::pow(q, 2.5); }},
      {"atan(x)", 0.7, [](double x, double* d) { const double q = 1 + x * x; d[0] = std::atan(x), d[1] = 1 / q, d[2] = -2 * x / (q * q), d[3] = (6 * x * x - 2) / (q * q * q); }},
      {"sinh(x)", 0.7, [](double x, double* d) { d[0] = std::sinh(x), d[1] = std::cosh(x), d[2] = std::sinh(x), d[3] = std::cosh(x); }},
      {"cosh(x)", 0.7, [](double x, double* d) { d[0] = std::cosh(x), d[1] = std::sinh(x), d[2] = std::cosh(x), d[3] = std::sinh(x); }},
      {"tanh(x)", 0.7, [](double x, double* d) { const double t = std::tanh(x); d[0] = t, d[1] = 1 - t * t, d[2] = -2 * t * (1 - t * t), d[3] = (1 - t * t) * (6 * t * t - 2); }},
      {"asinh(x)", 0.7, [](double x, double* d) { const double q = x * x + 1; d[0] = std::asinh(x), d[1] = 1 / std::sqrt(q), d[2] = -x / std::pow(q, 1.5), d[3] = (2 * x * x - 1) / std::pow(q, 2.5); }},
      {"acosh(x)", 1.7, [](double x, double* d) { const double q = x * x - 1; d[0] = std::acosh(x), d[1] = 1 / std::sqrt(q), d[2] = -x / std::pow(q, 1.5), d[3] = (2 * x * x + 1) / std::pow(q, 2.5); }},
      {"atanh(x)", 0.4, [](double x, double* d) { const double q = 1 - x * x; d[0] = std::atanh(x), d[1] = 1 / q, d[2] = 2 * x / (q * q), d[3] = (2 + 6 * x * x) / (q * q * q); }},
      {"exp(x)", 0.7, [](double x, double* d) { d[0] = d[1] = d[2] = d[3] = std::exp(x); }},
      {"ln(x)", 0.7, [](double x, double* d) { d[0] = std::log(x), d[1] = 1 / x, d[2] = -1 / (x * x), d[3] = 2 / (x * x * x); }},
      {"log(x)", 0.7, [](double x, double* d) { d[0] = std::log(x), d[1] = 1 / x, d[2] = -1 / (x * x), d[3] = 2 / (x * x * x); }},
      {"log10(x)", 0.7, [](double x, double* d) { const double l = std::log(10.0); d[0] = std::log10(x), d[1] = 1 / (x * l), d[2] = -1 / (x * x * l), d[3] = 2 / (x * x * x * l); }},
      {"log2(x)", 0.7, [](double x, double* d) { const double l = std::log(2.0); d[0] = std::log2(x), d[1] = 1 / (x * l), d[2] = -1 / (x * x * l), d[3] = 2 / (x * x * x * l); }},
      {"sqrt(x)", 0.7, [](double x, double* d) { d[0] = std::sqrt(x), d[1] = 0.5 / std::sqrt(x), d[2] = -0.25 / std::pow(x, 1.5), d[3] = 0.375 / std::pow(x, 2.5); }},
      {"abs(x)", -0.7, [](double x, double* d) { d[0] = -x, d[1] = -1, d[2] = 0, d[3] = 0; }},
      {"abs(x)", 0.7, [](double x, double* d) { d[0] = x, d[1] = 1, d[2] = 0, d[3] = 0; }},
      {"sign(x)", 0.7, [](double, double* d) { d[0] = 1, d[1] = d[2] = d[3] = 0; }},
      {"rint(x)", 0.7, [](double, double* d) { d[0] = 1, d[1] = d[2] = d[3] = 0; }},
      {"floor(x)", 0.7, [](double, double* d) { d[0] = 0, d[1] = d[2] = d[3] = 0; }},
      {"ceil(x)", 0.7, [](double, double* d) { d[0] = 1, d[1] = d[2] = d[3] = 0; }},
      {"-x", 0.7, [](double x, double* d) { d[0] = -x, d[1] = -1, d[2] = d[3] = 0; }},
      {"x^2.5", 0.7, [](double x, double* d) { d[0] = std::pow(x, 2.5), d[1] = 2.5 * std::pow(x, 1.5), d[2] = 3.75 * std::sqrt(x), d[3] = 1.875 / std::sqrt(x); }},
      {"pow(x, 2.5)", 0.7, [](double x, double* d) { d[0] = std::pow(x, 2.5), d[1] = 2.5 * std::pow(x, 1.5), d[2] = 3.75 * std::sqrt(x), d[3] = 1.875 / std::sqrt(x); }},
      {"x^(-2)", 0.7, [](double x, double* d) { d[0] = std::pow(x, -2), d[1] = -2 * std::pow(x, -3), d[2] = 6 * std::pow(x, -4), d[3] = -24 * std::pow(x, -5); }},
      {"x^7", -0.7, [](double x, double* d) { d[0] = std::pow(x, 7), d[1] = 7 * std::pow(x, 6), d[2] = 42 * std::pow(x, 5), d[3] = 210 * std::pow(x, 4); }},
      {"2^x", 0.7, [](double x, double* d) { const double l = std::log(2.0), v = std::pow(2.0, x); d[0] = v, d[1] = l * v, d[2] = l * l * v, d[3] = l * l * l * v; }},
      {"x^x", 0.7, [](double x, double* d) { const double v = std::pow(x, x), g = std::log(x) + 1; d[0] = v, d[1] = v * g, d[2] = v * (g * g + 1 / x), d[3] = v * (g * g * g + 3 * g / x - 1 / (x * x)); }},
      {"atan2(x, 0.7)", 0.3, [](double x, double* d) { const double c = 0.7, q = c * c + x * x; d[0] = std::atan2(x, c), d[1] = c / q, d[2] = -2 * c * x / (q * q), d[3] = c * (6 * x * x - 2 * c * c) / (q * q * q); }},
      {"atan2(0.7, x)", 0.3, [](double x, double* d) { const double c = 0.7, q = c * c + x * x; d[0] = std::atan2(c, x), d[1] = -c / q, d[2] = 2 * c * x / (q * q), d[3] = -c * (6 * x * x - 2 * c * c) / (q * q * q); }},
      {"fmod(3*x, 0.5)", 0.7, [](double x, double* d) { d[0] = std::fmod(3 * x, 0.5), d[1] = 3, d[2] = d[3] = 0; }},
      {"hypot(x, 0.6)", 0.7, [](double x, double* d) { const double h = std::hypot(x, 0.6); d[0] = h, d[1] = x / h, d[2] = 0.36 / (h * h * h), d[3] = -1.08 * x / std::pow(h, 5); }},
      {"sum(x, x^2, 1)", 0.7, [](double x, double* d) { d[0] = x + x * x + 1, d[1] = 1 + 2 * x, d[2] = 2, d[3] = 0; }},
      {"avg(x, x^2, 1)", 0.7, [](double x, double* d) { d[0] = (x + x * x + 1) / 3, d[1] = (1 + 2 * x) / 3, d[2] = 2.0 / 3, d[3] = 0; }},
      {"min(x, x^3, 2)", 0.7, [](double x, double* d) { d[0] = x * x * x, d[1] = 3 * x * x, d[2] = 6 * x, d[3] = 6; }},
      {"max(x, x^3, -2)", 0.7, [](double x, double* d) { d[0] = x, d[1] = 1, d[2] = 0, d[3] = 0; }},
      {"x*x*x/(1+x)", 0.7, [](double x, double* d) { const double q = 1 + x; d[0] = x * x * x / q, d[1] = (2 * x * x * x + 3 * x * x) / (q * q), d[2] = 2 * x * (x * x + 3 * x + 3) / (q * q * q), d[3] = 6 / (q * q * q * q); }},
      {"x^2 + 3*x - 1", 0.7, [](double x, double* d) { d[0] = x * x + 3 * x - 1, d[1] = 2 * x + 3, d[2] = 2, d[3] = 0; }},
  };
  return kCases;
}

}  // namespace

TEST_CASE("Taylor rules: f(s) of every function against its closed-form derivatives") {
  for (const Case& c : cases()) {
    const Tape t(with(c.f, "s"));
    const Taylor<4> y = t.at(c.x);
    double d[4];
    c.d(c.x, d);
    for (int k = 0; k < 4; ++k) near(y.derivative(k), d[k], c.f + " derivative " + std::to_string(k));
  }
}

TEST_CASE("Taylor rules: f(u(s)) through the chain rule, u = s^3/3 + 0.2 s") {
  // (f o u)' = f' u', (f o u)'' = f'' u'^2 + f' u'', (f o u)''' = f''' u'^3 + 3 f'' u' u'' + f' u'''
  const double s = 0.9;
  const double u = s * s * s / 3 + 0.2 * s, u1 = s * s + 0.2, u2 = 2 * s, u3 = 2;
  for (const Case& c : cases()) {
    const Tape t(with(c.f, "s^3/3 + 0.2*s - " + std::to_string(u) + " + " + std::to_string(c.x)));
    // u(s) shifted so that the argument is c.x at s (within the printed digits)
    const double x = s * s * s / 3 + 0.2 * s - std::stod(std::to_string(u)) +
                     std::stod(std::to_string(c.x));
    const Taylor<4> y = t.at(s);
    double d[4];
    c.d(x, d);
    near(y.derivative(0), d[0], c.f + " value");
    near(y.derivative(1), d[1] * u1, c.f + " chain 1");
    near(y.derivative(2), d[2] * u1 * u1 + d[1] * u2, c.f + " chain 2");
    near(y.derivative(3), d[3] * u1 * u1 * u1 + 3 * d[2] * u1 * u2 + d[1] * u3, c.f + " chain 3");
  }
}

TEST_CASE("Taylor rules: '?:' takes the branch of the value, one-sided at the joint") {
  const Tape t("s < 1 ? s^3 : 3*s - 2");  // C^1 at s = 1: f' = 3 both sides, f'' = 6 | 0
  const Taylor<4> left = t.at(0.999), at = t.at(1.0), right = t.at(1.001);
  near(left.derivative(2), 6 * 0.999, "left f''");
  near(at.derivative(1), 3, "joint f' (right branch)");
  near(at.derivative(2), 0, "joint f'' (right branch: s < 1 is false at 1)");
  near(right.derivative(1), 3, "right f'");
  const Tape u("s <= 1 ? s^3 : 3*s - 2");  // <=: the joint belongs to the left branch
  near(u.at(1.0).derivative(2), 6, "joint f'' with <= (left branch)");
  // the decision signature changes across the joint and only there
  const auto sig = [&](double x) {
    std::uint64_t h = 1469598103934665603ULL;
    Taylor<2> y[1];
    engine::evaluate_taylor<2>(t.tape, [&](int) { return Taylor<2>::variable(x); }, y, 1, &h);
    return h;
  };
  CHECK(sig(0.2) == sig(0.999));
  CHECK(sig(1.0) == sig(1.5));
  CHECK(sig(0.999) != sig(1.0));
}

TEST_CASE("Taylor: the values are evaluate()'s bit for bit on random expressions") {
  std::mt19937 rng(23);
  const char* const leaves[] = {"s", "2", "0.5", "-1.25", "s^2", "s^3", "3*s+1"};
  const char* const fns[] = {"sin", "cos", "tan", "exp", "sqrt", "abs", "atan", "sinh", "tanh",
                             "ln", "log10", "floor", "-"};
  std::function<std::string(int)> gen = [&](int d) -> std::string {
    if (d == 0 || rng() % 4 == 0)
      return leaves[rng() % 7];
    const std::string a = gen(d - 1), b = gen(d - 1);
    switch (rng() % 9) {
      case 0: return "(" + a + "+" + b + ")";
      case 1: return "(" + a + "-" + b + ")";
      case 2: return a + "*" + b;
      case 3: return "(" + a + ")/(" + b + ")";
      case 4: return "(" + a + ")^" + (rng() % 2 ? "1.5" : "3");
      case 5: return std::string(fns[rng() % 13]) + "(" + a + ")";
      case 6: return "atan2(" + a + "," + b + ")+hypot(" + a + "," + b + ")";
      case 7: return "(" + a + ">" + b + " ? " + a + " : " + b + ")";
      default: return "max(" + a + "," + b + ",s)";
    }
  };
  int compared = 0;
  for (int e = 0; e < 300; ++e) {
    const std::string expr = gen(4);
    const Tape t(expr, false);
    if (!t.ok)
      continue;  // a bytecode that is no tape (muparser's jumps past the end): the parser's
    for (double x : {-1.7, -0.3, 0.0, 0.25, 2.0, 31.0}) {
      double plain = 0.0;
      engine::evaluate(t.tape, [&](int) { return x; }, &plain, 1);
      const double taylor = t.at(x).c[0];
      const bool same = std::memcmp(&plain, &taylor, sizeof plain) == 0 ||
                        (std::isnan(plain) && std::isnan(taylor));
      CHECK_MESSAGE(same, expr << " at s = " << x << ": " << plain << " vs " << taylor);
      ++compared;
    }
  }
  CHECK(compared >= 1500);
}

TEST_CASE("Taylor: every function blocksim defines has a rule, another one is named") {
  mu::Parser p;
  engine::mup::define_functions(p);
  double s = 0.5;
  p.DefineVar("s", &s);
  for (const auto& [name, cb] : p.GetFunDef()) {
    const int argc = cb.GetArgc();
    std::string args = "s";
    for (int k = 1; k < (argc < 0 ? 2 : argc); ++k) args += ", s";
    p.SetExpr(name + "(" + args + ")");
    int n = 0;
    p.Eval(n);
    const auto tape = engine::mup::tape_of(p, &s, 1, n, true);
    REQUIRE(tape.has_value());
    CHECK_MESSAGE(!engine::mup::function_without_rule(p, *tape).has_value(), name);
  }
  p.DefineFun("bessel0", +[](double x) { return std::cos(x); });
  p.SetExpr("1 + bessel0(s)");
  p.Eval();
  const auto tape = engine::mup::tape_of(p, &s, 1, 1, true);
  REQUIRE(tape.has_value());
  CHECK(engine::mup::function_without_rule(p, *tape) == std::optional<std::string>("bessel0"));
}

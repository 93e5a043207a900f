#include "blocks/cobot/user_curve.h"

#include <cmath>
#include <numbers>

#include "engine/infra/errors.h"
#include "engine/loading/muparser_support.h"

namespace blocks::cobot {

UserCurve::UserCurve(const std::string& attr, const std::string& text, int n,
                     const std::string& required, const std::string& count,
                     const engine::ExpressionScope* params)
    : n_(n), text_(text) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw engine::ParameterError(attr, "attribute '" + attr + "': " + required);
  double probe = 0.0;
  mu::Parser p;
  try {
    engine::mup::define_functions(p);
    p.DefineVar("s", &probe);
    p.DefineConst("pi", std::numbers::pi);
    p.DefineConst("e", std::numbers::e);
    if (params)  // the block's own s shadows a parameter of that name
      engine::mup::define_parameters(p, *params,
                                     [](const std::string& name) { return name == "s"; });
    p.SetExpr(engine::mup::rewrite_indexing(text));
    int m = 0;
    p.Eval(m);  // checks the expression and counts its results
    if (m != n)
      throw engine::ParameterError(attr, "attribute '" + attr + "': expected " +
                                             std::to_string(n) +
                                             " comma-separated expressions in s (" + count +
                                             "), got " + std::to_string(m) + " in '" + text + "'");
  } catch (const mu::Parser::exception_type& e) {
    const std::string msg = engine::mup::restore_indexing(e.GetMsg());
    throw engine::ParameterError(attr, "attribute '" + attr + "': in '" + text + "': " + msg +
                                           " (names: s, pi, e, diagram parameters)");
  }
  auto tape = engine::mup::tape_of(p, &probe, 1, n, /*for_derivatives=*/true);
  if (!tape)
    throw engine::ParameterError(
        attr, "attribute '" + attr + "': in '" + text +
                  "': the expression cannot be differentiated (more than " +
                  std::to_string(engine::ExprTape::kMaxStack - 1) +
                  " values pending at once, or an assignment); split or simplify it");
  if (const auto fn = engine::mup::function_without_rule(p, *tape))
    throw engine::ParameterError(attr, "attribute '" + attr + "': in '" + text +
                                           "': function '" + *fn +
                                           "' has no derivative rule, so the derivatives "
                                           "cannot be computed");
  tape_ = std::move(*tape);
}

void UserCurve::eval2(double s, double* f, double* d1, double* d2) const {
  engine::Taylor<3> y[engine::ExprTape::kMaxStack];
  eval<3>(s, y);
  for (int c = 0; c < n_; ++c) {
    f[c] = y[c].c[0];
    d1[c] = y[c].c[1];
    d2[c] = 2.0 * y[c].c[2];
  }
}

std::uint64_t UserCurve::signature(double s) const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV offset basis
  engine::Taylor<1> y[engine::ExprTape::kMaxStack];
  eval<1>(s, y, &h);
  return h;
}

std::vector<UserCurve::Joint> UserCurve::joints(double from, double to, int points) const {
  std::vector<Joint> out;
  double prev_s = from;
  std::uint64_t prev = signature(from);
  for (int j = 1; j < points; ++j) {
    const double s = j + 1 == points ? to : from + (to - from) * j / (points - 1);
    const std::uint64_t sig = signature(s);
    if (sig != prev) {
      double lo = prev_s, hi = s;  // sig(lo) == prev != sig(hi)
      for (int it = 0; it < 200; ++it) {
        const double mid = lo + (hi - lo) / 2;
        if (mid <= lo || mid >= hi)
          break;
        (signature(mid) == prev ? lo : hi) = mid;
      }
      Joint q;
      q.s_left = lo;
      q.s_right = hi;
      q.f_left.resize(n_), q.f_right.resize(n_), q.d_left.resize(n_), q.d_right.resize(n_);
      Eigen::VectorXd dd(n_);
      eval2(lo, q.f_left.data(), q.d_left.data(), dd.data());
      eval2(hi, q.f_right.data(), q.d_right.data(), dd.data());
      out.push_back(std::move(q));
    }
    prev = sig;
    prev_s = s;
  }
  return out;
}

}  // namespace blocks::cobot

#include "blocks/cobot/user_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace {

// Value and first three derivatives of n components at s, and the signature there.
struct Sample {
  double s = 0.0;
  std::uint64_t sig = 0;
  double f[engine::ExprTape::kMaxStack] = {}, d1[engine::ExprTape::kMaxStack] = {};
  double d2[engine::ExprTape::kMaxStack] = {}, d3[engine::ExprTape::kMaxStack] = {};
};

// How much the change over [a, b] of the first derivative exceeds what the second and third
// derivatives at the ends allow a smooth piece, 4 (h max|f''| + h^2 max|f'''|), and the same
// for the value against the first and second derivatives; the largest over the components
// (<= 0: looks smooth).
double excess(const Sample& a, const Sample& b, int n) {
  const double h = b.s - a.s;
  double worst = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < n; ++c) {
    const double dT = std::abs(b.d1[c] - a.d1[c]);
    const double bT = 4.0 * (h * std::max(std::abs(a.d2[c]), std::abs(b.d2[c])) +
                             h * h * std::max(std::abs(a.d3[c]), std::abs(b.d3[c])));
    const double dR = std::abs(b.f[c] - a.f[c]);
    const double bR = 4.0 * (h * std::max(std::abs(a.d1[c]), std::abs(b.d1[c])) +
                             h * h * std::max(std::abs(a.d2[c]), std::abs(b.d2[c])));
    // a relative floor, so that rounding of a smooth piece never counts
    const double floor = 1e-12 * std::max({1.0, std::abs(a.f[c]), std::abs(a.d1[c])});
    double e = std::max(dT - bT, dR - bR) - floor;
    if (std::isnan(e))
      e = std::numeric_limits<double>::infinity();
    worst = std::max(worst, e);
  }
  return worst;
}

}  // namespace

std::vector<UserCurve::Joint> UserCurve::joints(double from, double to, int points) const {
  const auto sample = [&](double s, Sample& q) {
    q.s = s;
    q.sig = 1469598103934665603ULL;  // FNV offset basis, as signature()
    engine::Taylor<4> y[engine::ExprTape::kMaxStack];
    eval<4>(s, y, &q.sig);
    for (int c = 0; c < n_; ++c) {
      q.f[c] = y[c].c[0];
      q.d1[c] = y[c].c[1];
      q.d2[c] = 2.0 * y[c].c[2];
      q.d3[c] = 6.0 * y[c].c[3];
    }
  };
  std::vector<Joint> out;
  const auto joint = [&](double lo, double hi) {
    Joint q;
    q.f_left.resize(n_), q.f_right.resize(n_), q.d_left.resize(n_), q.d_right.resize(n_);
    Eigen::VectorXd dd(n_);
    // the two sides, stepped off a point where the derivative itself does not exist
    // (sqrt(x^2) at x = 0) by a few doubles
    for (int k = 0; k < 8; ++k, lo = std::nextafter(lo, -std::numeric_limits<double>::infinity())) {
      eval2(lo, q.f_left.data(), q.d_left.data(), dd.data());
      if (q.d_left.allFinite())
        break;
    }
    for (int k = 0; k < 8; ++k, hi = std::nextafter(hi, std::numeric_limits<double>::infinity())) {
      eval2(hi, q.f_right.data(), q.d_right.data(), dd.data());
      if (q.d_right.allFinite())
        break;
    }
    q.s_left = lo;
    q.s_right = hi;
    if (!out.empty() && out.back().s_right >= lo)
      return;  // the same joint, found from both of its grid intervals
    out.push_back(std::move(q));
  };
  Sample prev, cur, mid, a, b;
  sample(from, prev);
  for (int j = 1; j < points; ++j) {
    const double s = j + 1 == points ? to : from + (to - from) * j / (points - 1);
    sample(s, cur);
    if (cur.sig != prev.sig) {
      // A decision changes: narrow [lo, hi] (sig(lo) == prev.sig != sig(hi)) to adjacent doubles.
      double lo = prev.s, hi = s;
      for (int it = 0; it < 200; ++it) {
        const double m = lo + (hi - lo) / 2;
        if (m <= lo || m >= hi)
          break;
        (signature(m) == prev.sig ? lo : hi) = m;
      }
      joint(lo, hi);
    } else if (excess(prev, cur, n_) > 0.0) {
      // No decision, but more change than a smooth piece allows: follow the half that keeps
      // the larger excess down to adjacent doubles; report it if the excess is still there.
      a = prev, b = cur;
      for (int it = 0; it < 200; ++it) {
        const double m = a.s + (b.s - a.s) / 2;
        if (m <= a.s || m >= b.s)
          break;
        sample(m, mid);
        if (excess(a, mid, n_) >= excess(mid, b, n_))
          b = mid;
        else
          a = mid;
      }
      if (excess(a, b, n_) > 0.0)
        joint(a.s, b.s);
    }
    prev = cur;
  }
  return out;
}

}  // namespace blocks::cobot

#pragma once
/// Forward-mode automatic differentiation over an ExprTape: the tape run on truncated Taylor
/// series instead of doubles.
///
/// A Taylor<N> number holds the first N Taylor coefficients of a function of one variable s at
/// a point: c[k] = f^(k)(s) / k!, so f = c[0], f' = c[1], f'' = 2 c[2], f''' = 6 c[3]. Seeding
/// the variable s with {s, 1, 0, ...} and the other variables with {v, 0, ...} (constants),
/// evaluate_taylor() gives every result with its first N - 1 derivatives with respect to s,
/// exact to rounding: each token applies the recurrence of its operation to the coefficients
/// (Griewank and Walther, "Evaluating Derivatives", ch. 13): + - by coefficients, * by the
/// Cauchy product, / and the elementary functions by their standard recurrences; a function
/// f with f' = g(a) (asin, acos, atan, the inverse hyperbolic functions, ln, atan2) through
/// y_k = (1/k) sum_{j=1..k} j a_j g_{k-j}, with g's series built from a's by the other rules.
///
/// The value c[0] of every token is computed as evaluate() computes it (the same operation on
/// the same doubles, the same function pointer called), so the values are those of evaluate()
/// bit for bit; only the higher coefficients are new.
///
/// Piecewise expressions: a comparison, "?:", && and ||, abs, sign, rint, floor, ceil, fmod,
/// min, max and the branch of atan2 decide on the value; the derivatives are those of the
/// branch taken (at a joint: the one-sided derivatives of the side the comparison selects).
/// Those decisions are folded into a signature (`decisions`, optional): two points with the
/// same signature are on the same smooth piece of the expression, which is how a check finds
/// the joints of a piecewise path (bisection on the signature) and compares the two sides.
///
/// Rules exist for every function blocksim's expressions can call (ExprFn); a token whose
/// rule is ExprFn::kNone gives NaN derivatives here: the blocks that differentiate refuse such
/// a tape at load (mup::function_without_rule names the function). Allocates nothing (the
/// stack is a local array).

#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/model/expr_tape.h"

namespace engine {

template <int N>
struct Taylor {
  static_assert(N >= 1 && N <= 8, "Taylor: 1 to 8 coefficients");
  double c[N] = {};
  /// The constant v (all derivatives 0).
  static Taylor constant(double v) {
    Taylor t;
    t.c[0] = v;
    return t;
  }
  /// The variable itself at v: {v, 1, 0, ...}.
  static Taylor variable(double v) {
    Taylor t;
    t.c[0] = v;
    if constexpr (N > 1)
      t.c[1] = 1.0;
    return t;
  }
  /// The k-th derivative, k! c[k].
  double derivative(int k) const {
    double f = 1.0;
    for (int j = 2; j <= k; ++j) f *= j;
    return f * c[k];
  }
};

namespace taylor_detail {

template <int N>
using T = Taylor<N>;

template <int N>
inline T<N> mul(const T<N>& a, const T<N>& b) {
  T<N> r;
  r.c[0] = a.c[0] * b.c[0];
  for (int k = 1; k < N; ++k) {
    double s = 0.0;
    for (int j = 0; j <= k; ++j) s += a.c[j] * b.c[k - j];
    r.c[k] = s;
  }
  return r;
}

template <int N>
inline T<N> div(const T<N>& a, const T<N>& b) {
  T<N> q;
  q.c[0] = a.c[0] / b.c[0];
  for (int k = 1; k < N; ++k) {
    double s = a.c[k];
    for (int j = 1; j <= k; ++j) s -= b.c[j] * q.c[k - j];
    q.c[k] = s / b.c[0];
  }
  return q;
}

template <int N>
inline T<N> add(T<N> a, const T<N>& b) {
  for (int k = 0; k < N; ++k) a.c[k] += b.c[k];
  return a;
}

template <int N>
inline T<N> sub(T<N> a, const T<N>& b) {
  for (int k = 0; k < N; ++k) a.c[k] -= b.c[k];
  return a;
}

template <int N>
inline T<N> scale(T<N> a, double f) {
  for (int k = 0; k < N; ++k) a.c[k] *= f;
  return a;
}

// y with y_0 = y0 and y' = g(a) a': y_k = (1/k) sum_{j=1..k} j a_j g_{k-j}.
template <int N>
inline T<N> integrate(double y0, const T<N>& a, const T<N>& g) {
  T<N> y;
  y.c[0] = y0;
  for (int k = 1; k < N; ++k) {
    double s = 0.0;
    for (int j = 1; j <= k; ++j) s += j * a.c[j] * g.c[k - j];
    y.c[k] = s / k;
  }
  return y;
}

template <int N>
inline T<N> exp_series(double y0, const T<N>& a) {  // y' = y a'
  T<N> y;
  y.c[0] = y0;
  for (int k = 1; k < N; ++k) {
    double s = 0.0;
    for (int j = 1; j <= k; ++j) s += j * a.c[j] * y.c[k - j];
    y.c[k] = s / k;
  }
  return y;
}

template <int N>
inline T<N> sqrt_series(double y0, const T<N>& a) {  // y^2 = a
  T<N> y;
  y.c[0] = y0;
  for (int k = 1; k < N; ++k) {
    double s = a.c[k];
    for (int j = 1; j < k; ++j) s -= y.c[j] * y.c[k - j];
    y.c[k] = s / (2.0 * y0);
  }
  return y;
}

// sin and cos (hyperbolic: sinh and cosh) of a together: s' = c a', c' = -+ s a'.
template <int N>
inline void sin_cos(const T<N>& a, double s0, double c0, bool hyperbolic, T<N>& s, T<N>& c) {
  s.c[0] = s0;
  c.c[0] = c0;
  const double sign = hyperbolic ? 1.0 : -1.0;
  for (int k = 1; k < N; ++k) {
    double ss = 0.0, cc = 0.0;
    for (int j = 1; j <= k; ++j) {
      ss += j * a.c[j] * c.c[k - j];
      cc += j * a.c[j] * s.c[k - j];
    }
    s.c[k] = ss / k;
    c.c[k] = sign * cc / k;
  }
}

// tan (tanh): y' = (1 +- y^2) a'.
template <int N>
inline T<N> tan_series(double y0, const T<N>& a, double sign) {
  T<N> y, w;
  y.c[0] = y0;
  w.c[0] = 1.0 + sign * y0 * y0;
  for (int k = 1; k < N; ++k) {
    double s = 0.0;
    for (int j = 1; j <= k; ++j) s += j * a.c[j] * w.c[k - j];
    y.c[k] = s / k;
    double q = 0.0;
    for (int i = 0; i <= k; ++i) q += y.c[i] * y.c[k - i];
    w.c[k] = sign * q;
  }
  return y;
}

// a^n for an integer n (by squaring; negative n: 1 / a^-n).
template <int N>
inline T<N> int_pow(const T<N>& a, long long n) {
  const bool inv = n < 0;
  unsigned long long m = static_cast<unsigned long long>(inv ? -n : n);
  T<N> r = T<N>::constant(1.0), b = a;
  while (m) {
    if (m & 1)
      r = mul(r, b);
    m >>= 1;
    if (m)
      b = mul(b, b);
  }
  return inv ? div(T<N>::constant(1.0), r) : r;
}

template <int N>
inline bool is_constant(const T<N>& a) {
  for (int k = 1; k < N; ++k)
    if (a.c[k] != 0.0)
      return false;
  return true;
}

// a^b; y0 = std::pow(a0, b0) (evaluate()'s value).
template <int N>
inline T<N> pow_series(const T<N>& a, const T<N>& b, double y0) {
  T<N> y;
  if (is_constant(b)) {
    const double p = b.c[0];
    if (p == std::rint(p) && std::abs(p) <= 1024.0) {
      y = int_pow(a, static_cast<long long>(p));
    } else {
      // y' a = p y a': y_k = 1/(k a0) sum_{j=1..k} ((p + 1) j - k) a_j y_{k-j}
      y.c[0] = y0;
      for (int k = 1; k < N; ++k) {
        double s = 0.0;
        for (int j = 1; j <= k; ++j) s += ((p + 1.0) * j - k) * a.c[j] * y.c[k - j];
        y.c[k] = s / (k * a.c[0]);
      }
    }
  } else {
    // a^b = exp(b ln a)
    const T<N> l = integrate(std::log(a.c[0]), a, div(T<N>::constant(1.0), a));
    y = exp_series(y0, mul(b, l));
  }
  y.c[0] = y0;
  return y;
}

// The derivative series of a (order one less; the top coefficient 0).
template <int N>
inline T<N> deriv(const T<N>& a) {
  T<N> d;
  for (int k = 0; k + 1 < N; ++k) d.c[k] = (k + 1) * a.c[k + 1];
  return d;
}

// y with y_0 = y0 and derivative series d: y_k = d_{k-1} / k.
template <int N>
inline T<N> antideriv(double y0, const T<N>& d) {
  T<N> y;
  y.c[0] = y0;
  for (int k = 1; k < N; ++k) y.c[k] = d.c[k - 1] / k;
  return y;
}

inline void decide(std::uint64_t* h, std::uint64_t v) {
  if (h)
    *h = (*h ^ v) * 0x100000001b3ULL;  // FNV-1a step
}
inline std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

template <int N>
inline T<N> apply1(const ExprToken& k, const T<N>& a, std::uint64_t* h) {
  const double a0 = a.c[0];
  // A one-argument function (kFun, argc 1): the call evaluate() makes, with a0 alone.
  const double y0 = reinterpret_cast<double (*)(double)>(k.fn)(a0);
  const T<N> one = T<N>::constant(1.0);
  T<N> y;
  switch (k.rule) {
    case ExprFn::kSin:
    case ExprFn::kCos: {
      T<N> s, c;
      sin_cos(a, std::sin(a0), std::cos(a0), false, s, c);
      y = k.rule == ExprFn::kSin ? s : c;
      break;
    }
    case ExprFn::kSinh:
    case ExprFn::kCosh: {
      T<N> s, c;
      sin_cos(a, std::sinh(a0), std::cosh(a0), true, s, c);
      y = k.rule == ExprFn::kSinh ? s : c;
      break;
    }
    case ExprFn::kTan:
      y = tan_series(y0, a, 1.0);
      break;
    case ExprFn::kTanh:
      y = tan_series(y0, a, -1.0);
      break;
    case ExprFn::kAsin:  // g = 1/sqrt(1 - a^2)
    case ExprFn::kAcos: {
      const T<N> t = sub(one, mul(a, a));
      T<N> g = div(one, sqrt_series(std::sqrt(t.c[0]), t));
      if (k.rule == ExprFn::kAcos)
        g = scale(g, -1.0);
      y = integrate(y0, a, g);
      break;
    }
    case ExprFn::kAtan:
      y = integrate(y0, a, div(one, add(one, mul(a, a))));
      break;
    case ExprFn::kAsinh:
    case ExprFn::kAcosh: {
      const T<N> t = k.rule == ExprFn::kAsinh ? add(mul(a, a), one) : sub(mul(a, a), one);
      y = integrate(y0, a, div(one, sqrt_series(std::sqrt(t.c[0]), t)));
      break;
    }
    case ExprFn::kAtanh:
      y = integrate(y0, a, div(one, sub(one, mul(a, a))));
      break;
    case ExprFn::kExp:
      y = exp_series(y0, a);
      break;
    case ExprFn::kLn:
    case ExprFn::kLog10:
    case ExprFn::kLog2: {
      const double f = k.rule == ExprFn::kLn ? 1.0 : k.rule == ExprFn::kLog10 ? std::log(10.0)
                                                                            : std::log(2.0);
      y = integrate(y0, a, scale(div(one, a), 1.0 / f));
      break;
    }
    case ExprFn::kSqrt:
      y = sqrt_series(y0, a);
      break;
    case ExprFn::kAbs:
      decide(h, a0 >= 0);
      y = a0 >= 0 ? a : scale(a, -1.0);  // muparser's abs: v >= 0 ? v : -v
      break;
    case ExprFn::kSign:
    case ExprFn::kRint:
    case ExprFn::kFloor:
    case ExprFn::kCeil:
      decide(h, bits(y0));
      break;  // piecewise constant
    case ExprFn::kNeg:
      y = scale(a, -1.0);
      break;
    case ExprFn::kPlus:
      y = a;
      break;
    default:
      for (int j = 1; j < N; ++j) y.c[j] = std::nan("");
      break;
  }
  y.c[0] = y0;
  return y;
}

template <int N>
inline T<N> apply2(const ExprToken& k, const T<N>& a, const T<N>& b, std::uint64_t* h) {
  const double ab[2] = {a.c[0], b.c[0]};
  // A two-argument function (kFun, argc 2): the call evaluate() makes.
  const double y0 = reinterpret_cast<double (*)(double, double)>(k.fn)(ab[0], ab[1]);
  T<N> y;
  switch (k.rule) {
    case ExprFn::kAtan2: {  // atan2(a, b)' = (b a' - a b') / (a^2 + b^2)
      decide(h, (a.c[0] < 0) * 2 + (b.c[0] < 0));
      const T<N> d = div(sub(mul(b, deriv(a)), mul(a, deriv(b))), add(mul(a, a), mul(b, b)));
      y = antideriv(y0, d);
      break;
    }
    case ExprFn::kFmod: {  // a - q b, q = trunc(a0 / b0) constant on the piece
      const double q = std::trunc(a.c[0] / b.c[0]);
      decide(h, bits(q));
      y = sub(a, scale(b, q));
      break;
    }
    case ExprFn::kPow:
      y = pow_series(a, b, y0);
      break;
    case ExprFn::kHypot: {
      const T<N> t = add(mul(a, a), mul(b, b));
      y = sqrt_series(y0, t);
      break;
    }
    default:
      for (int j = 1; j < N; ++j) y.c[j] = std::nan("");
      break;
  }
  y.c[0] = y0;
  return y;
}

template <int N>
inline T<N> apply_multi(const ExprToken& k, const T<N>* a, std::uint64_t* h) {
  double v[ExprTape::kMaxStack];
  for (int j = 0; j < k.argc; ++j) v[j] = a[j].c[0];
  const double y0 = reinterpret_cast<double (*)(const double*, int)>(k.fn)(v, k.argc);
  T<N> y;
  switch (k.rule) {
    case ExprFn::kSum:
    case ExprFn::kAvg:
      for (int j = 0; j < k.argc; ++j) y = add(y, a[j]);
      if (k.rule == ExprFn::kAvg)
        y = scale(y, 1.0 / k.argc);
      break;
    case ExprFn::kMin:
    case ExprFn::kMax: {
      int pick = 0;  // the first argument that is the result
      while (pick + 1 < k.argc && !(v[pick] == y0)) ++pick;
      decide(h, static_cast<std::uint64_t>(pick));
      y = a[pick];
      break;
    }
    default:
      for (int j = 1; j < N; ++j) y.c[j] = std::nan("");
      break;
  }
  y.c[0] = y0;
  return y;
}

}  // namespace taylor_detail

/// Runs the tape on Taylor numbers: y[k] = result k for k < ny; var(i) returns variable i's
/// Taylor<N> (or something convertible). `decisions`, if not null, is updated with the
/// signature of the branches taken (see the file comment); start it at any fixed value.
template <int N, class Var>
inline void evaluate_taylor(const ExprTape& tape, Var&& var, Taylor<N>* y, int ny,
                            std::uint64_t* decisions = nullptr) {
  using namespace taylor_detail;
  using Tn = Taylor<N>;
  Tn st[ExprTape::kMaxStack];
  int i = 0;
  const auto cmp = [&](bool r) {
    decide(decisions, r);
    st[i] = Tn::constant(r);
  };
  for (const ExprToken* p = tape.tokens.data(); p->code != ExprCode::kEnd; ++p) {
    switch (p->code) {
      // clang-format off
      case ExprCode::kLE: --i; cmp(st[i].c[0] <= st[i + 1].c[0]); continue;
      case ExprCode::kGE: --i; cmp(st[i].c[0] >= st[i + 1].c[0]); continue;
      case ExprCode::kNEQ: --i; cmp(st[i].c[0] != st[i + 1].c[0]); continue;
      case ExprCode::kEQ: --i; cmp(st[i].c[0] == st[i + 1].c[0]); continue;
      case ExprCode::kLT: --i; cmp(st[i].c[0] < st[i + 1].c[0]); continue;
      case ExprCode::kGT: --i; cmp(st[i].c[0] > st[i + 1].c[0]); continue;
      case ExprCode::kAnd: --i; cmp(st[i].c[0] && st[i + 1].c[0]); continue;
      case ExprCode::kOr: --i; cmp(st[i].c[0] || st[i + 1].c[0]); continue;
      case ExprCode::kAdd: --i; st[i] = add(st[i], st[i + 1]); continue;
      case ExprCode::kSub: --i; st[i] = sub(st[i], st[i + 1]); continue;
      case ExprCode::kMul: --i; st[i] = mul(st[i], st[i + 1]); continue;
      case ExprCode::kDiv: --i; st[i] = div(st[i], st[i + 1]); continue;
      case ExprCode::kPow:
        --i;
        st[i] = pow_series(st[i], st[i + 1], std::pow(st[i].c[0], st[i + 1].c[0]));
        continue;
      case ExprCode::kIf: {
        const bool taken = st[i--].c[0] != 0;
        decide(decisions, taken);
        if (!taken) p += p->jump;
        continue;
      }
      case ExprCode::kElse: p += p->jump; continue;
      case ExprCode::kEndIf: continue;
      case ExprCode::kVar: st[++i] = var(p->var); continue;
      case ExprCode::kVal: st[++i] = Tn::constant(p->d2); continue;
      case ExprCode::kVarPow2: { const Tn b = var(p->var); st[++i] = mul(b, b); continue; }
      case ExprCode::kVarPow3: { const Tn b = var(p->var); st[++i] = mul(mul(b, b), b); continue; }
      case ExprCode::kVarPow4: {
        const Tn b = var(p->var);
        st[++i] = mul(mul(mul(b, b), b), b);
        continue;
      }
      case ExprCode::kVarMul: {
        const Tn b = var(p->var);
        Tn r;
        r.c[0] = b.c[0] * p->d + p->d2;
        for (int k = 1; k < N; ++k) r.c[k] = b.c[k] * p->d;
        st[++i] = r;
        continue;
      }
      case ExprCode::kFun:
        i -= p->argc - 1;
        if (p->argc == 1)
          st[i] = apply1(*p, st[i], decisions);
        else if (p->argc == 2)
          st[i] = apply2(*p, st[i], st[i + 1], decisions);
        else {  // 0 or 3..5 arguments: no rule; the value, NaN derivatives
          double v[5] = {};
          for (int j = 0; j < p->argc; ++j) v[j] = st[i + j].c[0];
          Tn r;
          r.c[0] = expr_detail::call(*p, v);
          for (int k = 1; k < N; ++k) r.c[k] = std::nan("");
          st[i] = r;
        }
        continue;
      case ExprCode::kFunMulti:
        i -= p->argc - 1;
        st[i] = apply_multi(*p, st + i, decisions);
        continue;
      case ExprCode::kAddVar: st[i] = add(st[i], Tn(var(p->var))); continue;
      case ExprCode::kSubVar: st[i] = sub(st[i], Tn(var(p->var))); continue;
      case ExprCode::kMulVar: st[i] = mul(st[i], Tn(var(p->var))); continue;
      case ExprCode::kDivVar: st[i] = div(st[i], Tn(var(p->var))); continue;
      case ExprCode::kAddVal: st[i].c[0] += p->d2; continue;
      case ExprCode::kSubVal: st[i].c[0] -= p->d2; continue;
      case ExprCode::kMulVal: st[i] = scale(st[i], p->d2); continue;
      case ExprCode::kDivVal:
        for (int k = 0; k < N; ++k) st[i].c[k] /= p->d2;
        continue;
      case ExprCode::kEnd: break;
        // clang-format on
    }
  }
  for (int k = 0; k < ny; ++k) y[k] = st[1 + k];
}

}  // namespace engine

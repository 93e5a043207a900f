// Tests of the chapter-5 reference generators (blocks/cobot/references.h): SPEC 2.2, 2.11,
// 5.2 (P-1) and the Fig 5.17 facts of SPEC 6. Each test states its tolerance and why.

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/references.h"

namespace {

using blocks::cobot::PathPoint;
using blocks::cobot::ResizePoint;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kRoundoff = 1e-12;   // closed-form algebra
constexpr double kFdStep = 1e-5;      // central differences: error h^2 |f'''|/6 + eps |f| / h
constexpr double kFiniteDiff = 1e-7;  // abs and rel, the suite's kFiniteDiff for h = 1e-5
constexpr double kPrinted6 = 5e-7;    // half a unit in the 6th printed decimal
constexpr double kPrinted5 = 5e-6;
constexpr double kPrinted4 = 5e-5;
constexpr double kPrinted3 = 5e-4;

// |got - want| <= tol, with both values in the failure message.
#define CHECK_CLOSE(got, want, tol)                \
  CHECK_MESSAGE(std::abs((got) - (want)) <= (tol), \
                #got " = " << (got) << ", want " << (want) << " +- " << (tol))

// kFiniteDiff tolerance for comparing a central difference with `want`.
double fd_tol(double want) {
  return kFiniteDiff * (1.0 + std::abs(want));
}

template <class F>
auto central(const F& f, double s, double h = kFdStep) {
  using V = decltype(f(s));
  return V((f(s + h) - f(s - h)) / (2.0 * h));
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> out;
  for (int j = 0; j < n; ++j) {
    out.push_back(a + (b - a) * j / (n - 1));
  }
  return out;
}

// FD of R matches T and FD of T matches kappaN (kFiniteDiff, absolute, |R| <= 15 m).
void check_path_derivatives(const std::function<PathPoint(double)>& path, double s) {
  INFO("s = " << s);
  const PathPoint p = path(s);
  const Vector3d dR = central([&](double x) -> Vector3d { return path(x).R; }, s);
  const Vector3d dT = central([&](double x) -> Vector3d { return path(x).T; }, s);
  CHECK((dR - p.T).cwiseAbs().maxCoeff() <= kFiniteDiff);
  CHECK((dT - p.kN).cwiseAbs().maxCoeff() <= kFiniteDiff);
}

}  // namespace

// =============================================================================================
// Workspace references

TEST_CASE("line_path, eqs. (5.64)-(5.66) / S-57: R = [x0, s, 0], T = [0, 1, 0], kappaN = 0") {
  const PathPoint p = blocks::cobot::line_path(0.7);
  CHECK(p.R == Vector3d(0.464, 0.7, 0.0));  // default x0, exact
  CHECK(p.T == Vector3d(0, 1, 0));
  CHECK(p.kN == Vector3d::Zero());
  CHECK(blocks::cobot::line_path(0.7, 0.3).R == Vector3d(0.3, 0.7, 0.0));
  for (const double s : {0.0, 0.4, 1.3}) {
    check_path_derivatives([](double x) { return blocks::cobot::line_path(x); }, s);
  }
}

TEST_CASE("helix_path, eqs. (5.67)-(5.69) / S-58: FD consistency, |T| = 1, SPEC 2.11 table") {
  struct Row {
    double c, k, a_k2, T3, turn, t_half, T2_0;  // T2_0 = a/k from the ER-10 table
  };
  const std::vector<Row> table = {{0.0, 0.46400, 2.15517, 0.0, 2.9154, 5.831, 1.0},
                                  {0.464, 0.65620, 1.07759, 0.70711, 4.1230, 8.246, 0.70711},
                                  {1.0, 1.10240, 0.38180, 0.90711, 6.9266, 13.853, 0.42090},
                                  {2.0, 2.05312, 0.11008, 0.97413, 12.9001, 25.800, 0.22600}};
  const double a = 0.464;
  for (const Row& row : table) {
    INFO("c = " << row.c);
    const auto path = [&](double s) { return blocks::cobot::helix_path(s, a, row.c); };
    for (const double s : {0.0, 0.8, 2.5, 6.0}) {
      check_path_derivatives(path, s);
      CHECK_CLOSE(path(s).T.norm(), 1.0, kRoundoff);        // |T| = 1
      CHECK_CLOSE(path(s).kN.norm(), row.a_k2, kPrinted5);  // |kappaN| = a/k^2
      CHECK_CLOSE(path(s).T(2), row.T3, kPrinted5);         // T_3 = c/k
    }
    const double turn = blocks::cobot::helix_turn_length(a, row.c);
    CHECK_CLOSE(turn / (2.0 * kPi), row.k, kPrinted5);  // k
    CHECK_CLOSE(turn, row.turn, kPrinted4);             // one turn s = 2 pi k
    CHECK_CLOSE(turn / 0.5, row.t_half, kPrinted3);     // t at U = 0.5 m/s
    const PathPoint end = path(turn);
    CHECK_CLOSE(end.R(0), a, kRoundoff);  // back at the start in XY after one turn
    CHECK_CLOSE(end.R(1), 0.0, kRoundoff);
    CHECK_CLOSE(end.R(2), 2.0 * kPi * row.c, kRoundoff);  // theta advances 2 pi c
    // ER-10: T(0) = [0, a/k, c/k], kappaN(0) = [-a/k^2, 0, 0].
    CHECK_CLOSE(path(0).T(0), 0.0, kRoundoff);
    CHECK_CLOSE(path(0).T(1), row.T2_0, kPrinted5);
    CHECK_CLOSE(path(0).kN(0), -row.a_k2, kPrinted5);
    CHECK_CLOSE(path(0).kN(1), 0.0, kRoundoff);
  }
  CHECK_THROWS_AS(blocks::cobot::helix_path(1.0, 0.0, 0.0), std::invalid_argument);
}

// =============================================================================================
// Swash-plate mechanism, SPEC 2.2

TEST_CASE("Mechanism: l(beta), eq. (3.5) / S-5, limits and agreement with S-3 via gamma (S-2)") {
  const blocks::cobot::Mechanism m;
  CHECK_CLOSE(m.l(0.0), 0.2725, kRoundoff);  // d_r + d_c, fully extended
  CHECK_CLOSE(m.l(kPi), 0.0225, kRoundoff);  // d_r - d_c
  for (const double beta : linspace(-4.0, 4.0, 41)) {
    const double l3 = m.d_r * std::cos(m.gamma(beta)) + m.d_c * std::cos(beta);  // S-3
    CHECK_CLOSE(m.l(beta), l3, kRoundoff);
    CHECK_CLOSE(m.l(-beta), m.l(beta), kRoundoff);             // even
    CHECK_CLOSE(m.l(beta + 2.0 * kPi), m.l(beta), kRoundoff);  // 2 pi-periodic
    CHECK_CLOSE(std::sin(m.gamma(beta)) * m.d_r, m.d_c * std::sin(beta), kRoundoff);  // S-1
  }
}

TEST_CASE("Mechanism: S-6 and S-7 match finite differences of S-5 and S-6") {
  const blocks::cobot::Mechanism m;
  for (const double beta : linspace(-3.0, 3.0, 31)) {
    INFO("beta = " << beta);
    CHECK_CLOSE(central([&](double b) { return m.l(b); }, beta), m.l_b(beta), fd_tol(0.0));
    CHECK_CLOSE(central([&](double b) { return m.l_b(b); }, beta), m.l_bb(beta), fd_tol(0.0));
  }
}

TEST_CASE("Mechanism::beta_from_l: SPEC 2.2 inverse table and round trip") {
  const blocks::cobot::Mechanism m;
  struct Row {
    double l, beta, deg, l_b;
  };
  for (const Row& row :
       {Row{0.2000, 0.82661, 47.36, -0.15947}, Row{0.2200, 0.69427, 39.78, -0.14197},
        Row{0.2260, 0.65099, 37.30, -0.13526}}) {
    INFO("l = " << row.l);
    const double beta = m.beta_from_l(row.l);
    CHECK_CLOSE(beta, row.beta, kPrinted5);
    CHECK_CLOSE(beta * 180.0 / kPi, row.deg, 5e-3);  // degrees printed with 2 decimals
    CHECK_CLOSE(m.l_b(beta), row.l_b, kPrinted5);
  }
  for (const double beta : linspace(0.0, kPi, 21)) {
    // Bisection to machine resolution; near beta = 0 and pi l is flat (dl/dbeta -> 0), so the
    // round trip is checked on l, not on beta.
    CHECK_CLOSE(m.l(m.beta_from_l(m.l(beta))), m.l(beta), kRoundoff);
  }
  CHECK_THROWS_WITH_AS(m.beta_from_l(0.3), doctest::Contains("outside the crank range"),
                       std::domain_error);
  CHECK_THROWS_AS(m.beta_from_l(0.02), std::domain_error);
}

// =============================================================================================
// Forced resize, Fig 5.17

TEST_CASE("DiscAngle and forced_resize at s = 0 (Fig 5.17, SPEC 6), S-59 and S-8") {
  const blocks::cobot::DiscAngle disc;
  double beta = 0, beta_p = 0, beta_pp = 0;
  disc.eval(0.0, beta, beta_p, beta_pp);
  CHECK_CLOSE(beta, 0.2, kRoundoff);
  CHECK_CLOSE(beta_p, 0.3, kRoundoff);
  CHECK_CLOSE(beta_pp, 0.0, kRoundoff);
  for (const double alpha : {-kPi / 6.0, kPi / 2.0, 7.0 * kPi / 6.0}) {  // identical for wheels
    const ResizePoint e = blocks::cobot::forced_resize(0.0, disc, {}, alpha);
    CHECK_CLOSE(e.E(0), 0.267903, kPrinted6);
    CHECK_CLOSE(e.dE(0), -0.013728, kPrinted6);
    CHECK_CLOSE(e.ddE(0), -0.020205, kPrinted6);
    CHECK(e.E(1) == alpha);
    CHECK(e.dE(1) == 0.0);
    CHECK(e.ddE(1) == 0.0);
  }
}

TEST_CASE("forced_resize: FD consistency and the Fig 5.20 range over one period") {
  const blocks::cobot::DiscAngle disc;
  const blocks::cobot::Mechanism mech;
  const auto e = [&](double s) { return blocks::cobot::forced_resize(s, disc, mech, 0.3); };
  for (const double s : linspace(0.0, 6.9, 24)) {
    INFO("s = " << s);
    double beta = 0, beta_p = 0, beta_pp = 0;
    disc.eval(s, beta, beta_p, beta_pp);
    CHECK_CLOSE(central(
                    [&](double x) {
                      double b = 0, bp = 0, bpp = 0;
                      disc.eval(x, b, bp, bpp);
                      return b;
                    },
                    s),
                beta_p, fd_tol(beta_p));
    CHECK_CLOSE(central([&](double x) { return e(x).E(0); }, s), e(s).dE(0), fd_tol(0.0));
    CHECK_CLOSE(central([&](double x) { return e(x).dE(0); }, s), e(s).ddE(0), fd_tol(0.0));
  }
  double l_min = 1, l_max = 0;
  for (const double s : linspace(0.0, 2.0 * kPi / 3.0, 20001)) {  // one period in s
    l_min = std::min(l_min, e(s).E(0));
    l_max = std::max(l_max, e(s).E(0));
  }
  CHECK_CLOSE(l_min, 0.26222, kPrinted5);
  CHECK_CLOSE(l_max, 0.27135, kPrinted5);
  CHECK_CLOSE(e(kPi / 6.0).E(0), l_min, kRoundoff);  // minimum at beta = 0.3, s = 0.5236
  CHECK_CLOSE(e(kPi / 2.0).E(0), l_max, kRoundoff);  // maximum at beta = 0.1, s = 1.5708
}

// =============================================================================================
// Free resize, proposal P-1 (SPEC 5.2)

TEST_CASE("P-1 bump b(x) = 64 x^3 (1-x)^3: peak, max |b'|, max |b''|, FD consistency") {
  using blocks::cobot::bump;
  using blocks::cobot::bump_d;
  using blocks::cobot::bump_dd;
  CHECK_CLOSE(bump(0.5), 1.0, kRoundoff);
  double max_d = 0, max_dd = 0;
  for (const double x : linspace(0.0, 1.0, 100001)) {
    max_d = std::max(max_d, std::abs(bump_d(x)));
    max_dd = std::max(max_dd, std::abs(bump_dd(x)));
  }
  CHECK_CLOSE(max_d, 3.4346, kPrinted4);
  CHECK_CLOSE(max_dd, 24.000, kPrinted3);
  for (const double x : linspace(0.01, 0.99, 50)) {
    CHECK_CLOSE(central(bump, x), bump_d(x), fd_tol(bump_d(x)));
    CHECK_CLOSE(central(bump_d, x), bump_dd(x), fd_tol(bump_dd(x)));
  }
  for (const double x : {-0.5, 0.0, 1.0, 1.5}) {  // outside the open window: zero
    CHECK(bump(x) == 0.0);
    CHECK(bump_d(x) == 0.0);
    CHECK(bump_dd(x) == 0.0);
  }
}

TEST_CASE("free_resize: C^2 at the window ends, FD consistency, Fig 5.8 peak rate") {
  const blocks::cobot::FreeResizeWindow win{0.1, 0.4, 0.05};  // E-5.3 wheel 1, P-2
  const double l0 = 0.2;
  const auto e = [&](double s) { return blocks::cobot::free_resize(s, l0, win, kPi / 2.0); };
  // One-sided limits at both ends agree: inside, at distance d from an end, |l - l0| <=
  // 64 dl (d/w)^3, |l'| <= 192 (dl/w) (d/w)^2, |l''| <= 384 (dl/w^2) (d/w); outside l = l0.
  for (const double end : {win.s0, win.s0 + win.w}) {
    for (const double d : {1e-3, 1e-5, 1e-7}) {
      const double x = d / win.w;
      for (const double s : {end - d, end + d}) {
        INFO("end = " << end << ", s = " << s);
        CHECK(std::abs(e(s).E(0) - l0) <= 64.0 * win.dl * x * x * x * (1.0 + 1e-9));
        CHECK(std::abs(e(s).dE(0)) <= 192.0 * win.dl / win.w * x * x * (1.0 + 1e-9));
        CHECK(std::abs(e(s).ddE(0)) <= 384.0 * win.dl / (win.w * win.w) * x * (1.0 + 1e-9));
      }
    }
  }
  // FD consistency away from the ends: |l''''| <= 24 * 64 dl / w^4 ~ 3e3 1/m^3 gives a
  // truncation h^2 |l''''| / 6 ~ 5e-8, inside fd_tol.
  for (const double s : linspace(0.0, 0.6, 60)) {
    if (std::abs(s - win.s0) < 1e-4 || std::abs(s - win.s0 - win.w) < 1e-4) {
      continue;
    }
    INFO("s = " << s);
    CHECK_CLOSE(central([&](double x) { return e(x).E(0); }, s), e(s).dE(0), fd_tol(e(s).dE(0)));
    CHECK_CLOSE(central([&](double x) { return e(x).dE(0); }, s), e(s).ddE(0), fd_tol(e(s).ddE(0)));
  }
  // Straddling an end l'' is continuous but l''' jumps by |b'''(0)| dl / w^3 = 384 dl / w^3:
  // the central difference of l' misses l'' = 0 by exactly that jump times h/4 (a jump in l''
  // would leave an O(1) error instead).
  const double h = kFdStep;
  const double jump3 = 384.0 * win.dl / (win.w * win.w * win.w);
  for (const double end : {win.s0, win.s0 + win.w}) {
    INFO("end = " << end);
    CHECK_CLOSE(central([&](double x) { return e(x).E(0); }, end), 0.0, kFiniteDiff);
    CHECK_CLOSE(std::abs(central([&](double x) { return e(x).dE(0); }, end)), jump3 * h / 4.0,
                1e-3 * jump3 * h);
  }
  CHECK_CLOSE(e(win.s0 + 0.5 * win.w).E(0), l0 + win.dl, kRoundoff);  // b(0.5) = 1
  double peak = 0;
  for (const double s : linspace(win.s0, win.s0 + win.w, 100001)) {
    peak = std::max(peak, std::abs(e(s).dE(0)));
  }
  CHECK_CLOSE(peak, 0.429, kPrinted3);  // 3.4346 dl / w, Fig 5.8
  CHECK_CLOSE(peak, 3.4346 * win.dl / win.w, kPrinted4 * win.dl / win.w);
}

TEST_CASE("free_resize without a window, constant_size, rejected window length") {
  for (const ResizePoint& e : {blocks::cobot::free_resize(0.3, 0.2, std::nullopt, 1.0),
                               blocks::cobot::constant_size(0.2, 1.0)}) {
    CHECK(e.E == Eigen::Vector2d(0.2, 1.0));
    CHECK(e.dE == Eigen::Vector2d::Zero());
    CHECK(e.ddE == Eigen::Vector2d::Zero());
  }
  const ResizePoint outside =
      blocks::cobot::free_resize(0.05, 0.2, blocks::cobot::FreeResizeWindow{0.1, 0.4, 0.05}, 1.0);
  CHECK(outside.E(0) == 0.2);  // before the window: exactly l0
  CHECK_THROWS_WITH_AS(
      blocks::cobot::free_resize(0.3, 0.2, blocks::cobot::FreeResizeWindow{0.1, 0.0, 0.05}, 1.0),
      doctest::Contains("window length w must be > 0 m, got 0"), std::invalid_argument);
}

TEST_CASE("P-1 smoothstep S(x) = 6x^5 - 15x^4 + 10x^3: monotone, C^2, FD consistency") {
  using blocks::cobot::smoothstep;
  using blocks::cobot::smoothstep_d;
  using blocks::cobot::smoothstep_dd;
  CHECK_CLOSE(smoothstep(0.5), 0.5, kRoundoff);
  CHECK_CLOSE(smoothstep_d(0.5), 1.875, kRoundoff);  // max S' = 30/16
  double prev = 0.0;
  for (const double x : linspace(0.0, 1.0, 1001)) {
    CHECK(smoothstep(x) >= prev);  // monotone
    prev = smoothstep(x);
  }
  for (const double x : linspace(0.01, 0.99, 50)) {
    CHECK_CLOSE(central(smoothstep, x), smoothstep_d(x), fd_tol(smoothstep_d(x)));
    CHECK_CLOSE(central(smoothstep_d, x), smoothstep_dd(x), fd_tol(smoothstep_dd(x)));
  }
  // Held at 0 before and 1 after; S' and S'' vanish at both ends (C^2 joins).
  for (const double x : {-0.5, 0.0}) {
    CHECK(smoothstep(x) == 0.0);
  }
  for (const double x : {1.0, 1.5}) {
    CHECK(smoothstep(x) == 1.0);
  }
  for (const double x : {-0.5, 0.0, 1.0, 1.5}) {
    CHECK(smoothstep_d(x) == 0.0);
    CHECK(smoothstep_dd(x) == 0.0);
  }
  CHECK_CLOSE(smoothstep(1e-6), 0.0, kRoundoff);
  CHECK_CLOSE(smoothstep(1.0 - 1e-6), 1.0, kRoundoff);
  // free_resize with the smoothstep: l0 + dl after the window, l0 before.
  const blocks::cobot::FreeResizeWindow win{0.1, 0.4, 0.05};
  const auto e = [&](double s) {
    return blocks::cobot::free_resize(s, 0.2, win, 1.0, blocks::cobot::ResizeProfile::kSmoothstep);
  };
  CHECK(e(0.05).E(0) == 0.2);
  CHECK_CLOSE(e(0.7).E(0), 0.25, kRoundoff);
  CHECK(e(0.7).dE(0) == 0.0);
  CHECK_CLOSE(e(0.3).E(0), 0.225, kRoundoff);  // S(0.5) = 0.5
}

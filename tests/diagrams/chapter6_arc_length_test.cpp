// Figure regressions of E-6.1, arc-length estimation with an exponentially decaying position
// error (SPEC 5.3, 4.8; Fig. 6.2, 6.3), diagrams/cobot/exp_6_1_arc_length_estimation.xml:
// helix a = 0.464 m, c = 1; R_c(t) = R(s(t)) + e0 exp(-t/tau), e0 = [0.05, -0.05, 0.10],
// tau = 1 s, s = U t with U = 0.5 m/s; S-61 every 1 ms from s_hat = 0 (proposal P-4).
// Expected values are SPEC's printed numbers (Fig. 6.3 facts, C.5) or closed forms typed here.

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter7_runs.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;
using tests::chapter7::helix;

constexpr double kU = 0.5;    // m/s, SPEC 5.1
constexpr double kC = 1.0;    // P-4
constexpr double kTau = 1.0;  // s, P-4
const Vector3d kE0(0.05, -0.05, 0.10);

const tests::Run& e61_run() {
  static const tests::Run r = tests::run_file("diagrams/cobot/exp_6_1_arc_length_estimation.xml");
  return r;
}

}  // namespace

TEST_CASE("E-6.1: the run completes over one helix turn with rows every 0.01 s (SPEC C.1)") {
  const tests::Run& r = e61_run();
  tests::chapter7::require_completed("E-6.1", r);
  const double t_end = 2.0 * tests::chapter7::kPi * std::hypot(0.464, kC) / kU;  // 13.8532 s
  const VectorXd t = r.col("t");
  const VectorXd k = VectorXd::LinSpaced(t.size(), 0.0, t.size() - 1.0);
  CHECK_NEAR(t, VectorXd(0.01 * k), tests::kRoundoff);
  CHECK(t[t.size() - 1] <= t_end);
  CHECK(t_end < t[t.size() - 1] + 0.01);
  // s = U t (the ramp of Fig. 6.2), one multiplication per row.
  CHECK_NEAR(r.col("s"), VectorXd(kU * t), tests::kRoundoff);
}

TEST_CASE("Fig. 6.3: s_hat - s at t = 0 is one S-61 step, e0 . T(0)") {
  // SPEC's printed s_hat - s at t = 0, 1, 3, 5, 8 s (+0.0697, +0.02295, +0.0033, +0.0006,
  // +0.00004) are facts of diagrams/cobot/facts_ch6.json, checked by ctest report.facts.
  const tests::Run& r = e61_run();
  tests::chapter7::require_completed("E-6.1", r);
  const VectorXd err = r.col("s_hat_err");
  // Closed form at t = 0: one S-61 step from s^(0) = 0 with R_c = R(0) + e0 gives
  // s_hat = (R_c - R(0)) . T(0) = e0 . T(0) = (-0.05 a + 0.10 c) / k = 0.069666...
  CHECK_NEAR(err[0], kE0.dot(helix(0.0, kC).T), tests::kRoundoff);
  CHECK_NEAR(r.col("s_hat")[0] - r.col("s")[0], err[0], tests::kExact);
}

TEST_CASE(
    "Fig. 6.3: s_hat - s decreases monotonically once the estimate has reached the foot point") {
  const tests::Run& r = e61_run();
  tests::chapter7::require_completed("E-6.1", r);
  const VectorXd err = r.col("s_hat_err");
  // Every logged row from the first sample on (rows are 10 samples apart).
  int violations = 0, first = -1;
  for (Eigen::Index k = 0; k + 1 < err.size(); ++k) {
    if (!(err[k + 1] < err[k])) {
      ++violations;
      if (first < 0)
        first = static_cast<int>(k);
    }
  }
  INFO("first non-decreasing step after row " << first);
  CHECK(violations == 0);
  CHECK(err[err.size() - 1] > 0.0);  // approaches 0 from above (the error has decayed 1e6x)
}

TEST_CASE("Fig. 6.3: the reference point at s_hat is the foot of the perpendicular from R_c") {
  // S-61 is the fixed-point iteration s <- g(s) = s + (R_c - R(s)) . T(s), with
  //   g'(s) = (R_c - R(s)) . kN(s),  |g'| <= rho = (|e0| + 1 mm) a / k^2 = 0.0472
  // near the fixed point s* (|R_c - R(s*)| <= |R_c - R(s)| = |e(t)| <= |e0|; the estimate is
  // within 1 mm of s*). Between samples the fixed point moves by at most
  //   D = |dR_c/dt| T_s / (1 - rho),  |dR_c/dt| <= U + |e0| / tau   (|T| = 1),
  // so after the start transient (rho^10 after the 10 samples to the second row) the distance
  // to s* obeys delta <= rho (delta + D), i.e. delta <= rho D / (1 - rho), and the projection
  // p = (R_c - R(s_hat)) . T(s_hat) = g(s_hat) - s_hat satisfies |p| <= (1 + rho) delta:
  //   |p| <= (1 + rho) rho (U + |e0|/tau) T_s / (1 - rho)^2 = 3.4e-5 m.
  const double k = std::hypot(0.464, kC);
  const double rho = (kE0.norm() + 1e-3) * 0.464 / (k * k);
  const double D = (kU + kE0.norm() / kTau) * tests::chapter7::kPeriod / (1.0 - rho);
  const double bound = (1.0 + rho) * rho * D / (1.0 - rho);
  REQUIRE(bound < 3.5e-5);  // the arithmetic above

  const tests::Run& r = e61_run();
  tests::chapter7::require_completed("E-6.1", r);
  const VectorXd s_hat = r.col("s_hat"), X = r.col("X"), Y = r.col("Y"), th = r.col("theta");
  const VectorXd Xr = r.col("X_ref"), Yr = r.col("Y_ref"), thr = r.col("theta_ref");
  double worst = 0.0, worst_t = 0.0;
  for (Eigen::Index j = 1; j < s_hat.size(); ++j) {
    const tests::chapter7::PathPoint ref = helix(s_hat[j], kC);
    // The logged reference is R(s_hat) of S-58 (l_u = 1: theta_ref = R_3).
    CHECK_NEAR(Vector3d(Xr[j], Yr[j], thr[j]), ref.R, tests::kRoundoff);
    const double p = (Vector3d(X[j], Y[j], th[j]) - ref.R).dot(ref.T);
    if (std::abs(p) > worst) {
      worst = std::abs(p);
      worst_t = 0.01 * static_cast<double>(j);
    }
  }
  MESSAGE("E-6.1: max |(R_c - R(s_hat)) . T(s_hat)| over t >= 0.01 s = "
          << worst << " m at t = " << worst_t << " s (bound " << bound << " m)");
  CHECK(worst <= bound);
}

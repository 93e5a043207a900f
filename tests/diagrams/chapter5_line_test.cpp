// Figure regressions of E-5.3, straight line with free resize (SPEC 5.3; Fig. 5.7-5.11),
// diagrams/cobot/exp_5_3_line_free_resize.xml. Expected values are SPEC's printed numbers or
// closed forms typed here; every tolerance says where it comes from.
//
// On the line (S-57: R = [0.464, s, 0], T = [0, 1, 0], kappaN = 0, theta = 0) the closed form
// S-48/S-49 reduces to v_i = [0, 1] + l_i' e_r,i and a_i = l_i'' e_r,i, e_r,i = [cos a_i,
// sin a_i], so (S-41, S-46, S-47)
//   phi_i = atan2(1 + l_i' sin a_i, l_i' cos a_i),   u_i / U = sqrt(1 + 2 l_i' sin a_i + l_i'^2),
//   phidot_i = -U l_i'' cos a_i / (1 + 2 l_i' sin a_i + l_i'^2),
// with sin a_1 = sin a_3 = -1/2, cos a_1 = -cos a_3 = sqrt(3)/2 (SPEC prints 0.86603).

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter5_runs.h"
#include "tests/support/tolerances.h"

namespace {

using namespace tests::chapter5;
using Eigen::VectorXd;

const double kSqrt3_2 = std::sqrt(3.0) / 2.0;
const double kX0 = 0.464;  // line abscissa [m], S-57
// P-2: w = 0.4 m, dl = 0.05 m for wheels 1 (from s = 0.1 m) and 3 (from s = 0.3 m).
const FreeProfile kProfile[3] = {{0.1, 0.4, 0.05}, {0.0, 1.0, 0.0}, {0.3, 0.4, 0.05}};
const double kSinA[3] = {-0.5, 1.0, -0.5};
const double kCosA[3] = {kSqrt3_2, 0.0, -kSqrt3_2};

// Closed form of the line (header comment) for wheel i (1-based) at arc length s.
double phi_line(int i, double s) {
  const double dl = kProfile[i - 1].dl_ds(s);
  return std::atan2(1.0 + dl * kSinA[i - 1], dl * kCosA[i - 1]);
}
double v2_line(int i, double s) {
  const double dl = kProfile[i - 1].dl_ds(s);
  return 1.0 + 2.0 * dl * kSinA[i - 1] + dl * dl;
}
double phidot_line(int i, double s) {
  return -kU * kProfile[i - 1].d2l_ds2(s) * kCosA[i - 1] / v2_line(i, s);
}

// f(s) evaluated at every logged s.
template <class F>
VectorXd over_s(const VectorXd& s, F f) {
  VectorXd out(s.size());
  for (Eigen::Index k = 0; k < s.size(); ++k) out[k] = f(s[k]);
  return out;
}

}  // namespace

TEST_CASE(
    "E-5.3 line + free resize: the dissertation's validation r_i,s = r_i,r and "
    "phi_i = unwrap(atan2) (RK4, 1 ms, SPEC A.4)") {
  const Validation v = check_experiment("E-5.3 RK4", line_run(), line_t_end(), kValidation);
  // SPEC A.4 measured 5.7e-12 m / 1.1e-11 rad and sets 1e-9 as the engine tolerance for RK4.
  CHECK(v.max_position < kRk4Validation);
  CHECK(v.max_angle < kRk4Validation);
}

TEST_CASE(
    "E-5.3 line + free resize: the same validation with CVODE BDF (rtol 1e-10, "
    "atol 1e-12)") {
  // The integrated states are read from CVODE's dense output at the output times; the
  // unwrapped atan2 reference is a function of s only, exact at those times. The error is
  // the integration error alone (measured ~6e-9 m, ~2e-8 rad).
  check_experiment("E-5.3 CVODE BDF rtol 1e-10 atol 1e-12", line_cvode_run(), line_t_end(),
                   kValidation);
}

TEST_CASE("Fig. 5.7: arc length s = U t is a ramp of slope U = 0.5 m/s, in every chapter-5 run") {
  const tests::Run* runs[] = {&line_run(), &helix_c1_run(), &helix_c2_run(), &forced_run(),
                              &free_run()};
  for (const tests::Run* r : runs) {
    const VectorXd t = r->col("t");
    // s = U t is one multiplication per row: roundoff.
    CHECK_NEAR(r->col("s"), VectorXd(kU * t), tests::kRoundoff);
    // U is a constant source: exactly 0.5 on every row.
    CHECK_NEAR(r->col("U"), VectorXd::Constant(t.size(), kU), tests::kExact);
  }
}

TEST_CASE(
    "Fig. 5.8: free-resize reference speed dl_i/ds on the line: wheel 1 from s = 0.1, "
    "wheel 3 from s = 0.3, wheel 2 zero, one positive then one negative lobe, peak "
    "3.4346 dl/w") {
  const tests::Run& r = line_run();
  const VectorXd s = r.col("s");

  // SPEC's peak: max |dl_i/ds| = 3.4346 dl/w = 0.429 (3 decimals printed), taken from the
  // engine's output. The peak is smooth (b'' = 0 there, P-1), so the largest sampled row is
  // within max|b^(3)| (dl/w^3) (ds/2)^2 / 2 ~ 4e-5 of it (ds = 0.005 m): inside kHalf3.
  for (const int i : {1, 3}) {
    INFO("wheel " << i);
    const VectorXd dl = r.col("dE" + std::to_string(i) + "[1]");
    CHECK(std::abs(dl.maxCoeff() - 0.429) <= kHalf3);
    CHECK(std::abs(-dl.minCoeff() - 0.429) <= kHalf3);
  }

  // Wheel 2 has no resize: its profile (and every dalpha/ds) is exactly zero.
  CHECK_NEAR(r.col("dE2[1]"), VectorXd::Zero(s.size()), tests::kExact);
  for (int i = 1; i <= 3; ++i) {
    CHECK_NEAR(r.col("dE" + std::to_string(i) + "[2]"), VectorXd::Zero(s.size()), tests::kExact);
  }

  for (const int i : {1, 3}) {
    INFO("wheel " << i);
    const FreeProfile& p = kProfile[i - 1];
    const VectorXd dl = r.col("dE" + std::to_string(i) + "[1]");
    // The whole profile is the P-1 closed form (analytic, SPEC 4.3): roundoff.
    CHECK_NEAR(dl, over_s(s, [&](double x) { return p.dl_ds(x); }), tests::kRoundoff);

    const double mid = p.s0 + p.w / 2.0, end = p.s0 + p.w;
    int first_after = -1;
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      INFO("s = " << s[k]);
      if (s[k] <= p.s0) {
        CHECK(dl[k] == 0.0);  // no expansion before s0: exactly 0
      } else if (s[k] >= end - 1e-9) {
        // after the window; on the row s = s0 + w itself (s - s0)/w rounds to 1 - 1 ulp, so
        // b' there is ~1e-31 rather than 0: roundoff.
        CHECK(std::abs(dl[k]) <= kRound);
      } else if (s[k] < mid - 1e-9) {
        CHECK(dl[k] > 0.0);  // positive lobe (expanding)
        if (first_after < 0)
          first_after = static_cast<int>(k);
      } else if (s[k] > mid + 1e-9) {
        CHECK(dl[k] < 0.0);  // negative lobe (retracting)
      }
    }
    // ... and > 0 on the first row after s0 (s0 + 0.005 m).
    REQUIRE(first_after > 0);
    CHECK(s[first_after] == doctest::Approx(p.s0 + kRowDs).epsilon(1e-12));

    // Peak |dl/ds| = 3.4346 dl/w (half a unit of 3.4346, scaled by dl/w); the sampled peak
    // misses the true one by at most the sampling error of chapter5_runs.h.
    const double scale = p.dl / p.w;
    check_printed_max("max dl/ds", sampled_max(dl), 3.4346 * scale, kHalf4 * scale);
    check_printed_min("min dl/ds", sampled_min(dl), -3.4346 * scale, kHalf4 * scale);
  }
}

TEST_CASE(
    "Fig. 5.9: line paths: r_2 = (0.464, s + l_2), r_1 = (0.464 + 0.86603 l_1, s - 0.5 l_1),"
    " r_3 = (0.464 - 0.86603 l_3, s - 0.5 l_3), straight and parallel to y while l_i is "
    "constant") {
  const tests::Run& r = line_run();
  const VectorXd s = r.col("s");
  CHECK(std::abs(kSqrt3_2 - 0.86603) <= kHalf5);  // SPEC's 0.86603 is cos(pi/6) rounded

  // Centre on X = 0.464, Y = s, theta = 0 (S-57): roundoff.
  CHECK_NEAR(r.col("X"), VectorXd::Constant(s.size(), kX0), tests::kRoundoff);
  CHECK_NEAR(r.col("Y"), s, tests::kRoundoff);
  CHECK_NEAR(r.col("theta"), VectorXd::Zero(s.size()), tests::kRoundoff);

  const double dx[3] = {kSqrt3_2, 0.0, -kSqrt3_2}, dy[3] = {-0.5, 1.0, -0.5};
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const FreeProfile& p = kProfile[i - 1];
    const VectorXd x_want = over_s(s, [&](double x) { return kX0 + dx[i - 1] * p.l(x); });
    const VectorXd y_want = over_s(s, [&](double x) { return x + dy[i - 1] * p.l(x); });
    // Reference wheel (Fig 5.6, S-73): closed-form algebra, roundoff.
    CHECK_NEAR(wcol(r, "x", i, "_ref"), x_want, tests::kRoundoff);
    CHECK_NEAR(wcol(r, "y", i, "_ref"), y_want, tests::kRoundoff);
    // Simulated wheel (integrated, Fig 5.5): SPEC A.4 RK4 tolerance.
    CHECK_NEAR(wcol(r, "x", i), x_want, kSimTol);
    CHECK_NEAR(wcol(r, "y", i), y_want, kSimTol);

    // While l_i is constant (outside [s0, s0 + w]) the simulated path is parallel to y:
    // x_i = 0.464 + dx_i * 0.2 on every such row (A.4 tolerance).
    const VectorXd x = wcol(r, "x", i);
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      if (p.inside(s[k]))
        continue;
      INFO("s = " << s[k]);
      CHECK(std::abs(x[k] - (kX0 + dx[i - 1] * kL0)) <= kRk4Validation);
    }
  }
}

TEST_CASE(
    "Fig. 5.10: line steering angles: wheel 2 at pi/2 with u_2 = U, during a window "
    "phi_1 = atan2(1 - 0.5 l_1', 0.86603 l_1'), ranges of phi_1, phi_3, phidot_{1,3}, "
    "u_{1,3}/U") {
  const tests::Run& r = line_run();
  const VectorXd s = r.col("s");
  const auto n = s.size();

  // Wheel 2: reference angle atan2(1, 0) = pi/2 and zero rate (roundoff); integrated angle
  // within A.4's tolerance; speed u_2 = U |[0, 1]| = U (roundoff).
  CHECK_NEAR(r.col("phi2_ref"), VectorXd::Constant(n, kPi / 2), tests::kRoundoff);
  CHECK_NEAR(r.col("phi2"), VectorXd::Constant(n, kPi / 2), kSimTol);
  CHECK_NEAR(r.col("phidot2"), VectorXd::Zero(n), tests::kRoundoff);
  CHECK_NEAR(r.col("u2"), VectorXd::Constant(n, kU), tests::kRoundoff);

  for (const int i : {1, 3}) {
    INFO("wheel " << i);
    const FreeProfile& p = kProfile[i - 1];
    const VectorXd phi_want = over_s(s, [&](double x) { return phi_line(i, x); });
    // phi_1 = atan2(1 - 0.5 l_1', 0.86603 l_1'), phi_3 = atan2(1 - 0.5 l_3', -0.86603 l_3'):
    // the reference (Atan2 + Unwrap of the kinematics' t_i) to roundoff, the integrated
    // angle to A.4's tolerance. Outside the window l' = 0 and both are pi/2.
    CHECK_NEAR(wcol(r, "phi", i, "_ref"), phi_want, tests::kRoundoff);
    CHECK_NEAR(wcol(r, "phi", i), phi_want, kSimTol);
    // Steering rate and speed against the closed form. The engine's kinematics is the
    // chapter-4 route or the closed form; SPEC A.1 bounds their difference by 1e-10 relative.
    CHECK_NEAR(wcol(r, "phidot", i), over_s(s, [&](double x) { return phidot_line(i, x); }),
               kKinTol);
    CHECK_NEAR(wcol(r, "u", i), over_s(s, [&](double x) { return kU * std::sqrt(v2_line(i, x)); }),
               kKinTol);

    // Below pi/2 while wheel 1 expands (above while it retracts); wheel 3 the other way.
    const VectorXd phi = wcol(r, "phi", i);
    const double sign = (i == 1) ? -1.0 : 1.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double mid = p.s0 + p.w / 2;
      if (!p.inside(s[k]) || std::abs(s[k] - mid) < 1e-9)
        continue;
      INFO("s = " << s[k]);
      const double expanding = (s[k] < mid) ? 1.0 : -1.0;
      CHECK(sign * expanding * (phi[k] - kPi / 2) > 0.0);
    }
  }

  // Ranges (P-2, 4 decimals printed): half a unit plus the sampling error.
  check_printed_min("phi_1", sampled_min(r.col("phi1")), 1.1286, kHalf4);
  check_printed_max("phi_1", sampled_max(r.col("phi1")), 1.8678, kHalf4);
  check_printed_min("phi_3", sampled_min(r.col("phi3")), 1.2738, kHalf4);
  check_printed_max("phi_3", sampled_max(r.col("phi3")), 2.0130, kHalf4);

  // phidot_{1,3} in [-3.49, 3.49] rad/s is the union over wheels 1 and 3 (SPEC C.4); printed
  // with 2 decimals: half a unit 0.005.
  const Extremum max1 = sampled_max(r.col("phidot1")), max3 = sampled_max(r.col("phidot3"));
  const Extremum min1 = sampled_min(r.col("phidot1")), min3 = sampled_min(r.col("phidot3"));
  check_printed_max("max phidot_{1,3}", max1.value >= max3.value ? max1 : max3, 3.49, 5e-3);
  check_printed_min("min phidot_{1,3}", min1.value <= min3.value ? min1 : min3, -3.49, 5e-3);
  // ... and each wheel alone is asymmetric (C.4): wheel 1 does not reach -3.49 (its minimum
  // is about -3.10 rad/s: |v|^2 = 1 - l' + l'^2 differs between the two lobes), and wheel 3
  // (phidot_3(s) = -phidot_1(s), same profile) does not reach +3.49.
  CHECK(min1.value > -3.49 + 0.1);
  CHECK(max3.value < 3.49 - 0.1);

  // u_{1,3}/U in [0.8689, 1.2703] (both wheels share |v|^2 = 1 - l' + l'^2).
  for (const int i : {1, 3}) {
    const VectorXd ratio = wcol(r, "u", i) / kU;
    check_printed_min("u_" + std::to_string(i) + "/U", sampled_min(ratio), 0.8689, kHalf4);
    check_printed_max("u_" + std::to_string(i) + "/U", sampled_max(ratio), 1.2703, kHalf4);
  }
}

TEST_CASE(
    "Fig. 5.11: line l_i = |r_i,s - [X, Y]| equals the reference l_i(s), wheels 1 and 3 "
    "go 0.2 -> 0.25 -> 0.2, wheel 2 stays 0.2") {
  const tests::Run& r = line_run();
  const VectorXd s = r.col("s");
  const auto last = s.size() - 1;
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const FreeProfile& p = kProfile[i - 1];
    const VectorXd l_want = over_s(s, [&](double x) { return p.l(x); });
    const VectorXd l_sim = wcol(r, "l", i);
    CHECK_NEAR(r.col("E" + std::to_string(i) + "[1]"), l_want, tests::kRoundoff);  // reference
    // |l_s - l_r| <= |r_s - r_r|: A.4's tolerance.
    CHECK_NEAR(l_sim, l_want, kSimTol);
    CHECK(std::abs(l_sim[0] - 0.2) <= kRk4Validation);
    CHECK(std::abs(l_sim[last] - 0.2) <= kRk4Validation);  // windows end at 0.5 / 0.7 < 1 m
    // Peak b(1/2) = 1 at s0 + w/2, which is a row (0.3 m, 0.5 m): no sampling error.
    const double peak = kL0 + p.dl;
    CHECK(std::abs(sampled_max(l_sim).value - peak) <= kRk4Validation);
    CHECK(std::abs(sampled_min(l_sim).value - 0.2) <= kRk4Validation);
  }
  CHECK(kL0 + kProfile[0].dl == doctest::Approx(0.25));  // SPEC's 0.25 (P-2)
}

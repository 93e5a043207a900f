// Figure regressions of E-5.4.3, helix c = 1 with free resize (SPEC 5.3; Fig. 5.21-5.24),
// diagrams/cobot/exp_5_4_3_helix_free_resize.xml. Expected values are SPEC's printed numbers
// or closed forms typed here: the P-1 profile with P-3's values (w = 1.5 m, dl_1 = 0.10 m from
// s = 2.375 m, dl_3 = 0.05 m from s = 4.75 m), and the fixed-size helix of Fig 5.13/5.14 whose
// run (E-5.4.1 c = 1) is compared row by row.

#include <cmath>
#include <complex>
#include <string>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter5_runs.h"
#include "tests/support/tolerances.h"

namespace {

using namespace tests::chapter5;
using Eigen::VectorXd;

const double kC = 1.0;
const double kK = helix_k(kC);
const FreeProfile kProfile[3] = {{2.375, 1.5, 0.10}, {0.0, 1.0, 0.0}, {4.75, 1.5, 0.05}};
const double kRho[3] = {0.64500, 0.50527, 0.30751};  // SPEC Fig 5.13 base circles [m]

// Rows of a wheel outside its resize window (its whole run for wheel 2). The window's end
// rows belong to the outside: l_i = l0 there (and l_i' = l_i'' = 0).
bool outside(int i, double s) {
  return !kProfile[i - 1].inside(s);
}

template <class F>
VectorXd over_s(const VectorXd& s, F f) {
  VectorXd out(s.size());
  for (Eigen::Index k = 0; k < s.size(); ++k) out[k] = f(s[k]);
  return out;
}

}  // namespace

TEST_CASE(
    "E-5.4.3 helix + free resize: the dissertation's validation r_i,s = r_i,r and "
    "phi_i = unwrap(atan2) (RK4, 1 ms, SPEC A.4)") {
  const Validation v = check_experiment("E-5.4.3 RK4", free_run(), helix_t_end(kC), kValidation);
  CHECK(v.max_position < kRk4Validation);  // SPEC A.4: 4.2e-14 m, 8.0e-14 rad; tolerance 1e-9
  CHECK(v.max_angle < kRk4Validation);
}

TEST_CASE(
    "E-5.4.3 helix + free resize: the same validation with CVODE BDF (rtol 1e-10, "
    "atol 1e-12)") {
  // Integrated states from CVODE's dense output at the output times; the unwrapped atan2
  // reference is a function of s only. Measured ~1e-8 m / ~2e-8 rad, well inside 1e-6.
  check_experiment("E-5.4.3 CVODE BDF rtol 1e-10 atol 1e-12", free_cvode_run(), helix_t_end(kC),
                   kValidation);
}

TEST_CASE(
    "Fig. 5.21: helix free-resize speed profile: windows [2.375, 3.875] (wheel 1) and "
    "[4.75, 6.25] (wheel 3), one positive then one negative lobe as on the line") {
  const tests::Run& r = free_run();
  const VectorXd s = r.col("s");
  CHECK_NEAR(r.col("dE2[1]"), VectorXd::Zero(s.size()), tests::kExact);
  const double window_end[3] = {3.875, 0.0, 6.25};
  for (const int i : {1, 3}) {
    INFO("wheel " << i);
    const FreeProfile& p = kProfile[i - 1];
    CHECK(p.s0 + p.w == doctest::Approx(window_end[i - 1]).epsilon(1e-15));
    const VectorXd dl = r.col("dE" + std::to_string(i) + "[1]");
    CHECK_NEAR(dl, over_s(s, [&](double x) { return p.dl_ds(x); }), tests::kRoundoff);
    const double mid = p.s0 + p.w / 2, end = p.s0 + p.w;
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      INFO("s = " << s[k]);
      if (s[k] <= p.s0) {
        CHECK(dl[k] == 0.0);  // before the window: exactly 0
      } else if (s[k] >= end - 1e-9) {
        CHECK(std::abs(dl[k]) <= kRound);  // after it (the end row: (s - s0)/w = 1 - 1 ulp)
      } else if (s[k] < mid - 1e-9) {
        CHECK(dl[k] > 0.0);
      } else if (s[k] > mid + 1e-9) {
        CHECK(dl[k] < 0.0);
      }
    }
    // Same character as Fig 5.8: peak |dl/ds| = 3.4346 dl/w.
    const double scale = p.dl / p.w;
    check_printed_max("max dl/ds", sampled_max(dl), 3.4346 * scale, kHalf4 * scale);
    check_printed_min("min dl/ds", sampled_min(dl), -3.4346 * scale, kHalf4 * scale);
  }
}

TEST_CASE(
    "Fig. 5.22: helix free-resize paths: outside the windows wheel 1 runs on the 0.64500 m"
    " circle and wheel 3 on the 0.30751 m one, wheel 3's excursion is smaller") {
  const tests::Run& r = free_run();
  const VectorXd s = r.col("s");
  // 2.375 m = 0.343 turn, 4.75 m = 0.686 turn (3 decimals).
  CHECK(std::abs(2.375 / (2 * kPi * kK) - 0.343) <= kHalf3);
  CHECK(std::abs(4.75 / (2 * kPi * kK) - 0.686) <= kHalf3);

  double excursion[3] = {0, 0, 0};
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const VectorXd dist = hypot(wcol(r, "x", i), wcol(r, "y", i));
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      if (outside(i, s[k])) {
        INFO("s = " << s[k]);
        // On the base circle of Fig 5.13 (half a unit of SPEC's 5th decimal; the simulated
        // position is within 1e-9 of the reference).
        CHECK(std::abs(dist[k] - kRho[i - 1]) <= kHalf5);
      }
      excursion[i - 1] = std::max(excursion[i - 1], std::abs(dist[k] - kRho[i - 1]));
    }
  }
  INFO("excursions from the base circle: " << excursion[0] << ", " << excursion[1] << ", "
                                           << excursion[2] << " m");
  CHECK(excursion[1] <= kHalf5);       // wheel 2 never leaves its circle
  CHECK(excursion[0] > 0.05);          // wheel 1 leaves it (l up to 0.30 m)
  CHECK(excursion[2] > 0.01);          // wheel 3 too, ...
  CHECK(excursion[2] < excursion[0]);  // ... but less
}

TEST_CASE(
    "Fig. 5.23: helix free-resize steering angles: wheel 2 identical to Fig. 5.14's run, "
    "wheels 1 and 3 identical outside their windows, phi_1^C in [1.0159, 1.6880], "
    "phi_3^C in [0.9702, 1.5572]") {
  const tests::Run& r = free_run();
  const tests::Run& fixed = helix_c1_run();
  const VectorXd s = r.col("s");
  REQUIRE(s.size() == fixed.col("s").size());
  CHECK_NEAR(s, fixed.col("s"), tests::kExact);

  // Wheel 2 sees the same inputs (E_2 = [0.2, pi/2], E_2' = E_2'' = 0) as in E-5.4.1 c = 1:
  // every column agrees to roundoff.
  for (const char* stem : {"phi", "phidot", "u", "x", "y", "l"}) {
    INFO("column " << stem << "2");
    CHECK_NEAR(wcol(r, stem, 2), wcol(fixed, stem, 2), tests::kRoundoff);
  }
  CHECK_NEAR(r.col("phi2_c"), fixed.col("phi2_c"), tests::kRoundoff);
  CHECK_NEAR(r.col("phi2_ref"), fixed.col("phi2_ref"), tests::kRoundoff);

  // Wheels 1 and 3 outside their windows: the same as in Fig 5.14 (each wheel depends only on
  // its own E_i). Kinematics outputs to A.1's tolerance; integrated states to twice A.4's
  // (each run is within 1e-9 of the exact path).
  for (const int i : {1, 3}) {
    INFO("wheel " << i);
    const VectorXd phidot = wcol(r, "phidot", i), phidot_f = wcol(fixed, "phidot", i);
    const VectorXd u = wcol(r, "u", i), u_f = wcol(fixed, "u", i);
    const VectorXd phi = wcol(r, "phi", i), phi_f = wcol(fixed, "phi", i);
    const VectorXd phi_c = wcol(r, "phi", i, "_c"), phi_c_f = wcol(fixed, "phi", i, "_c");
    const VectorXd x = wcol(r, "x", i), x_f = wcol(fixed, "x", i);
    const VectorXd y = wcol(r, "y", i), y_f = wcol(fixed, "y", i);
    double inside_change = 0.0;
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      if (!outside(i, s[k])) {
        inside_change = std::max(inside_change, std::abs(phi_c[k] - phi_c_f[k]));
        continue;
      }
      INFO("s = " << s[k]);
      CHECK(tests::near(phidot[k], phidot_f[k], kKinTol));
      CHECK(tests::near(u[k], u_f[k], kKinTol));
      CHECK(std::abs(phi[k] - phi_f[k]) <= 2 * kRk4Validation);
      CHECK(std::abs(phi_c[k] - phi_c_f[k]) <= 2 * kRk4Validation);
      CHECK(std::abs(x[k] - x_f[k]) <= 2 * kRk4Validation);
      CHECK(std::abs(y[k] - y_f[k]) <= 2 * kRk4Validation);
    }
    // ... and they do change where resizing happens.
    CHECK(inside_change > 0.1);
  }

  // Body-frame ranges (P-3, 4 decimals): half a unit plus the sampling error.
  check_printed_min("phi_1^C", sampled_min(r.col("phi1_c")), 1.0159, kHalf4);
  check_printed_max("phi_1^C", sampled_max(r.col("phi1_c")), 1.6880, kHalf4);
  check_printed_min("phi_3^C", sampled_min(r.col("phi3_c")), 0.9702, kHalf4);
  check_printed_max("phi_3^C", sampled_max(r.col("phi3_c")), 1.5572, kHalf4);
}

TEST_CASE(
    "Fig. 5.24: helix free-resize L_i: l_i equals the integral of the speed profile and "
    "returns to 0.2 after each window") {
  const tests::Run& r = free_run();
  const VectorXd s = r.col("s");
  const auto n = s.size();
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const FreeProfile& p = kProfile[i - 1];
    const VectorXd l_sim = wcol(r, "l", i);
    const VectorXd profile = r.col("dE" + std::to_string(i) + "[1]");
    // l_i(s) = 0.2 + integral of the logged profile dl_i/ds (composite trapezoid over the
    // rows). Trapezoid error <= (s - s0) h^2/12 max|l'''|, l''' = dl/w^3 b''' with
    // max|b'''| = 384; plus A.4's tolerance on the simulated l_i.
    const double trap_bound = p.w * kRowDs * kRowDs / 12.0 * p.dl / (p.w * p.w * p.w) * kBumpD3Max;
    double integral = kL0, worst = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      if (k > 0)
        integral += 0.5 * kRowDs * (profile[k] + profile[k - 1]);
      worst = std::max(worst, std::abs(l_sim[k] - integral));
    }
    INFO("max |l_i - (0.2 + integral of dl_i/ds)| = " << worst << ", bound " << trap_bound);
    CHECK(worst <= trap_bound + kRk4Validation);
    // ... and equals the P-1 closed form itself (A.4's tolerance).
    CHECK_NEAR(l_sim, over_s(s, [&](double x) { return p.l(x); }), kSimTol);
    // Back to 0.2 after the window (and before it); peak l0 + dl at the window's middle
    // (3.125 m, 5.5 m: rows, no sampling error).
    for (Eigen::Index k = 0; k < n; ++k) {
      if (outside(i, s[k])) {
        INFO("s = " << s[k]);
        CHECK(std::abs(l_sim[k] - kL0) <= kRk4Validation);
      }
    }
    CHECK(std::abs(l_sim.maxCoeff() - (kL0 + p.dl)) <= kRk4Validation);
  }
}

// Figure regressions of E-5.4.2, helix c = 1 with the size forced by the swash plate (SPEC 5.3;
// Fig. 5.17-5.20), diagrams/cobot/exp_5_4_2_helix_forced_resize.xml. Expected values are
// SPEC's printed numbers or closed forms typed here: beta(s) = 0.1 sin(3 s) + 0.2 rad (S-59,
// reading A of ER-11) and the slider-crank l(beta) with its derivatives (S-5..S-8, in
// chapter5_runs.cpp).

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter5_runs.h"
#include "tests/support/tolerances.h"

namespace {

using namespace tests::chapter5;
using Eigen::VectorXd;

const double kC = 1.0;
const double kAmp = 0.1, kFreq = 3.0, kOff = 0.2;  // c_amp [rad], c_freq [rad/m], c_off [rad]

double beta(double s) {
  return kAmp * std::sin(kFreq * s) + kOff;
}
double dbeta(double s) {
  return kAmp * kFreq * std::cos(kFreq * s);
}
double ddbeta(double s) {
  return -kAmp * kFreq * kFreq * std::sin(kFreq * s);
}
// l, l' = l_b beta', l'' = l_bb beta'^2 + l_b beta'' (S-8).
double l_of_s(double s) {
  return crank(beta(s)).l;
}
double dl_of_s(double s) {
  return crank(beta(s)).l_b * dbeta(s);
}
double ddl_of_s(double s) {
  const Crank c = crank(beta(s));
  return c.l_bb * dbeta(s) * dbeta(s) + c.l_b * ddbeta(s);
}

template <class F>
VectorXd over_s(const VectorXd& s, F f) {
  VectorXd out(s.size());
  for (Eigen::Index k = 0; k < s.size(); ++k) out[k] = f(s[k]);
  return out;
}

// Rows k that are strict local minima (sign = +1) or maxima (sign = -1) of f.
std::vector<int> local_extrema(const VectorXd& f, double sign) {
  std::vector<int> rows;
  for (Eigen::Index k = 1; k + 1 < f.size(); ++k) {
    if (sign * (f[k] - f[k - 1]) < 0 && sign * (f[k + 1] - f[k]) >= 0) {
      rows.push_back(static_cast<int>(k));
    }
  }
  return rows;
}

}  // namespace

TEST_CASE(
    "E-5.4.2 helix + forced resize: the dissertation's validation r_i,s = r_i,r and "
    "phi_i = unwrap(atan2) (RK4, 1 ms, SPEC A.4)") {
  const Validation v = check_experiment("E-5.4.2 RK4", forced_run(), helix_t_end(kC), kValidation);
  CHECK(v.max_position < kRk4Validation);  // SPEC A.4: 1.5e-14 m, 6.0e-14 rad; tolerance 1e-9
  CHECK(v.max_angle < kRk4Validation);
}

TEST_CASE(
    "Fig. 5.17: forced-resize generator: at s = 0 beta = 0.2, beta' = 0.3, beta'' = 0, "
    "l = 0.267903, l' = -0.013728, l'' = -0.020205, identical for the three wheels") {
  const tests::Run& r = forced_run();
  const VectorXd s = r.col("s");
  const auto n = s.size();
  // SPEC's s = 0 values: exact for beta (sin 0 = 0); 6 printed decimals for l, l', l''.
  CHECK(r.col("beta")[0] == doctest::Approx(0.2).epsilon(1e-15));
  CHECK(r.col("dbeta")[0] == doctest::Approx(0.3).epsilon(1e-15));
  CHECK(std::abs(r.col("ddbeta")[0]) <= kRound);
  // The run's l, l', l'' at s = 0 against the printed numbers are facts of
  // diagrams/cobot/facts_ch5.json (Fig. 5.17, ctest report.facts); the typed closed forms give
  // the same numbers (checks S-5..S-8 as typed here).
  CHECK(std::abs(l_of_s(0) - 0.267903) <= kHalf6);
  CHECK(std::abs(dl_of_s(0) - (-0.013728)) <= kHalf6);
  CHECK(std::abs(ddl_of_s(0) - (-0.020205)) <= kHalf6);

  // Every row: the generator's outputs are the closed forms (analytic, SPEC 4.3): roundoff.
  CHECK_NEAR(r.col("beta"), over_s(s, beta), tests::kRoundoff);
  CHECK_NEAR(r.col("dbeta"), over_s(s, dbeta), tests::kRoundoff);
  CHECK_NEAR(r.col("ddbeta"), over_s(s, ddbeta), tests::kRoundoff);
  CHECK_NEAR(r.col("l"), over_s(s, l_of_s), tests::kRoundoff);
  CHECK_NEAR(r.col("dl"), over_s(s, dl_of_s), tests::kRoundoff);
  CHECK_NEAR(r.col("ddl"), over_s(s, ddl_of_s), tests::kRoundoff);
  // E_i = [l, alpha_i], E_i' = [l', 0] for i = 1, 2, 3: the same signal, exactly.
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const std::string E = "E" + std::to_string(i), dE = "dE" + std::to_string(i);
    CHECK_NEAR(r.col(E + "[1]"), r.col("l"), tests::kExact);
    CHECK_NEAR(r.col(E + "[2]"), VectorXd::Constant(n, kAlpha[i - 1]), tests::kRoundoff);
    CHECK_NEAR(r.col(dE + "[1]"), r.col("dl"), tests::kExact);
    CHECK_NEAR(r.col(dE + "[2]"), VectorXd::Zero(n), tests::kExact);
  }
}

TEST_CASE(
    "Fig. 5.18: helix + forced resize paths: size within [0.26222, 0.27135] m, simulated "
    "= reference") {
  const tests::Run& r = forced_run();
  // Centre starts at [0.464, 0, 0] (SPEC 5.1).
  CHECK(std::abs(r.col("X")[0] - kA) <= kRound);
  CHECK(std::abs(r.col("Y")[0]) <= kRound);
  CHECK(std::abs(r.col("theta")[0]) <= kRound);

  // beta in [0.1, 0.3] and l decreasing on [0, pi]: l in [l(0.3), l(0.1)] (SPEC 6, reading A).
  CHECK(std::abs(crank(0.3).l - 0.26222) <= kHalf5);
  CHECK(std::abs(crank(0.1).l - 0.27135) <= kHalf5);
  // "+-4.6 mm about 0.2668"
  CHECK(std::abs((0.27135 - 0.26222) / 2 - 0.0046) <= 5e-5);
  CHECK(std::abs((0.27135 + 0.26222) / 2 - 0.2668) <= 5e-5);

  const VectorXd l_ref = r.col("E1[1]");
  check_printed_min("reference size", sampled_min(l_ref), 0.26222, kHalf5);
  check_printed_max("reference size", sampled_max(l_ref), 0.27135, kHalf5);
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const VectorXd l_sim = wcol(r, "l", i);
    // Simulated size |r_i,s - [X, Y]| = reference size (A.4's tolerance).
    CHECK_NEAR(l_sim, r.col("E" + std::to_string(i) + "[1]"), kSimTol);
    CHECK(l_sim.minCoeff() >= 0.26222 - kHalf5);
    CHECK(l_sim.maxCoeff() <= 0.27135 + kHalf5);
  }
  // Simulated wheels pass through the reference crosses (the validation, A.4 tolerance).
  const Validation v = validate(r);
  CHECK(v.max_position <= kRk4Validation);
}

TEST_CASE(
    "Fig. 5.19: helix + forced resize steering angles: phi_i^C ranges (1.3591-1.4036), "
    "(2.0751-2.1089), (1.0202-1.0883), phi_i(0) = (1.40070, 2.10889, 1.02024), world "
    "change over the turn (6.25510, 6.25302, 6.34189), phidot_i in [0.403, 0.520]") {
  const tests::Run& r = forced_run();
  const VectorXd t = r.col("t");
  const double phic_lo[3] = {1.3591, 2.0751, 1.0202}, phic_hi[3] = {1.4036, 2.1089, 1.0883};
  const double change_spec[3] = {6.25510, 6.25302, 6.34189};
  // SPEC's "world change over one turn" is not taken at the last logged row (t = 13.85 s,
  // s = 6.925 m) as SPEC C.1 says: there the change is smaller by phidot * 3 ms ~ 1.3e-3 rad
  // (closed form S-41..S-49 gives 6.253862, 6.251722, 6.340386). Nor is it at the exact turn
  // end t_end = 13.853225 s (6.255191, 6.253117, 6.342003). SPEC's numbers are the values at
  // t = 13.853 s, the last 1-ms RK4 step not after t_end (closed form: 6.255098, 6.253020,
  // 6.341890). The test therefore compares at t = 13.853 s, extrapolated from the last row with
  // the logged rate (bound of chapter5_runs.h), within half a unit of SPEC's 5th decimal.
  const double t_spec = std::floor(helix_t_end(kC) / 0.001) * 0.001;
  CHECK(t_spec == doctest::Approx(13.853).epsilon(1e-12));

  double phidot_min = 1e300, phidot_max = -1e300;
  Extremum lo_all, hi_all;
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const VectorXd phi = wcol(r, "phi", i), phidot = wcol(r, "phidot", i);
    // Body-frame ranges, 4 decimals: half a unit plus the sampling error.
    const VectorXd phi_c = wcol(r, "phi", i, "_c");
    check_printed_min("phi_i^C", sampled_min(phi_c), phic_lo[i - 1], kHalf4);
    check_printed_max("phi_i^C", sampled_max(phi_c), phic_hi[i - 1], kHalf4);
    // The body-frame angles are no longer constant ("vary more than without resizing").
    CHECK(phi_c.maxCoeff() - phi_c.minCoeff() > 0.03);
    // phi_i(0) against SPEC's (1.40070, 2.10889, 1.02024): a fact of facts_ch5.json (Fig. 5.19).

    const Extrapolated end = extrapolate(t, phi, phidot, t_spec);
    INFO("world change at t = 13.853 s: " << end.value - phi[0] << " +- " << end.error);
    CHECK(std::abs(end.value - phi[0] - change_spec[i - 1]) <= kHalf5 + end.error);

    const Extremum lo = sampled_min(phidot), hi = sampled_max(phidot);
    if (lo.value < phidot_min) {
      phidot_min = lo.value;
      lo_all = lo;
    }
    if (hi.value > phidot_max) {
      phidot_max = hi.value;
      hi_all = hi;
    }
  }
  // phidot over all wheels within [0.403, 0.520], 3 decimals: the true minimum 0.402675
  // (wheel 3) rounds to 0.403, consistent with half a unit (5e-4) of the 3rd decimal.
  check_printed_min("phidot_i (all wheels)", lo_all, 0.403, kHalf3);
  check_printed_max("phidot_i (all wheels)", hi_all, 0.520, kHalf3);
}

TEST_CASE(
    "Fig. 5.20: helix + forced resize l_i: identical for the three wheels, period 2 pi/3 "
    "in s, minimum 0.26222 at s = 0.5236 + n 2.0944, maximum 0.27135 at s = 1.5708 + n "
    "2.0944") {
  const tests::Run& r = forced_run();
  const VectorXd s = r.col("s");
  const VectorXd l1 = r.col("l1");
  // The engine's size at the extremal s of the reference: beta = 0.3 (sin 3s = 1) at
  // s = pi/6 + 2 pi n/3 and beta = 0.1 at pi/2 + 2 pi n/3, so l1 there is the slider-crank
  // l(0.3) and l(0.1) (S-5). The nearest row is within half a row (0.0025 m) of the
  // extremum, where l is flat: |l''| (ds/2)^2 / 2 < 2e-7 m, inside kHalf6, plus the
  // simulation tolerance.
  auto row_at = [&](double s_target) {
    Eigen::Index k = 0;
    (s.array() - s_target).abs().minCoeff(&k);
    return k;
  };
  for (int n = 0; n < 3; ++n) {
    const double s_hi = kPi / 6 + n * 2 * kPi / 3, s_lo = kPi / 2 + n * 2 * kPi / 3;
    INFO("turn " << n);
    CHECK(std::abs(l1[row_at(s_hi)] - crank(0.3).l) <= kHalf6 + kSimTol.abs);
    CHECK(std::abs(l1[row_at(s_lo)] - crank(0.1).l) <= kHalf6 + kSimTol.abs);
  }

  // Identical for the three wheels (simulated, A.4's tolerance).
  CHECK_NEAR(r.col("l2"), l1, kSimTol);
  CHECK_NEAR(r.col("l3"), l1, kSimTol);
  // Period 2 pi/3: the simulated size follows l(beta(s)), which has it, on every row.
  CHECK_NEAR(l1, over_s(s, l_of_s), kSimTol);

  // Local extrema of the simulated size over the turn s in [0, 6.925]: minima at
  // s = 0.5236, 2.6180, 4.7124, 6.8068; maxima at 1.5708, 3.6652, 5.7596. The extremal row
  // lies within one row spacing (0.005 m) of the true extremum; SPEC's s has 4 decimals.
  const std::vector<int> mins = local_extrema(l1, +1.0), maxs = local_extrema(l1, -1.0);
  REQUIRE(mins.size() == 4);
  REQUIRE(maxs.size() == 3);
  for (int n = 0; n < 4; ++n) {
    INFO("minimum " << n << " at s = " << s[mins[n]] << ", l = " << l1[mins[n]]);
    CHECK(std::abs(s[mins[n]] - (0.5236 + n * 2.0944)) <= kRowDs + kHalf4);
    const Extremum e = sampled_min(l1, mins[n] - 1, mins[n] + 1);
    check_printed_min("local minimum", e, 0.26222, kHalf5);
  }
  for (int n = 0; n < 3; ++n) {
    INFO("maximum " << n << " at s = " << s[maxs[n]] << ", l = " << l1[maxs[n]]);
    CHECK(std::abs(s[maxs[n]] - (1.5708 + n * 2.0944)) <= kRowDs + kHalf4);
    const Extremum e = sampled_max(l1, maxs[n] - 1, maxs[n] + 1);
    check_printed_max("local maximum", e, 0.27135, kHalf5);
  }
}

// Figure regressions of E-5.4.1 run b, helix with fixed size and c = 2 (SPEC 5.3; Fig. 5.15,
// 5.16), diagrams/cobot/exp_5_4_1_helix_fixed_c2.xml. Expected values are SPEC's printed
// numbers or closed forms typed here.
//
// Closed form for c = 2 (SPEC 6, Fig 5.15 [D]), p = s/k, theta = 2p, psi_i = 2p + alpha_i:
//   r_i = a e^{jp} + l e^{j(2p + alpha_i)},
//   v_i = dr_i/ds = (j/k) e^{jp} (a + 2 l e^{j(p + alpha_i)})            (S-48, omega = 2/k)
// so u_i/U = |v_i| = |a + 2l e^{j(p + alpha_i)}| / k and phi_i = arg v_i = p + pi/2 +
// arg(a + 2 l e^{j(p + alpha_i)}); since 2l < a the last term stays in (-pi/2, pi/2), so the
// principal arg is continuous and phi_i gains exactly 2 pi per turn (winding number 1).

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
using cplx = std::complex<double>;

const double kC = 2.0;
const double kK = helix_k(kC);  // 2.05312 m

cplx lever(int i, double s) {
  return kA + 2.0 * kL0 * std::polar(1.0, s / kK + kAlpha[i - 1]);
}
double ratio_c2(int i, double s) {
  return std::abs(lever(i, s)) / kK;
}
double phi_c2(int i, double s) {
  return s / kK + kPi / 2 + std::arg(lever(i, s));
}
cplx wheel_c2(int i, double s) {
  const double p = s / kK;
  return kA * std::polar(1.0, p) + kL0 * std::polar(1.0, 2.0 * p + kAlpha[i - 1]);
}

template <class F>
VectorXd over_s(const VectorXd& s, F f) {
  VectorXd out(s.size());
  for (Eigen::Index k = 0; k < s.size(); ++k) out[k] = f(s[k]);
  return out;
}

}  // namespace

TEST_CASE(
    "E-5.4.1 helix c = 2, fixed size: the dissertation's validation r_i,s = r_i,r and "
    "phi_i = unwrap(atan2) (RK4, 1 ms, SPEC A.4)") {
  const Validation v =
      check_experiment("E-5.4.1 c = 2 RK4", helix_c2_run(), helix_t_end(kC), kValidation);
  CHECK(v.max_position < kRk4Validation);  // SPEC A.4: 1.6e-14 m, 7.8e-14 rad; tolerance 1e-9
  CHECK(v.max_angle < kRk4Validation);
}

TEST_CASE(
    "Fig. 5.15: helix c = 2 paths: theta = 2 s/k, closed wheel curves r_i = a e^{jp} + "
    "l e^{j(2p + alpha_i)}, u_i/U in [0.03117, 0.42082] for every wheel") {
  const tests::Run& r = helix_c2_run();
  const VectorXd s = r.col("s");
  const auto n = s.size();
  CHECK(std::abs(kK - 2.05312) <= kHalf5);
  CHECK(std::abs(2.0 * kPi * kK - 12.9001) <= kHalf4);  // one turn (P-5)
  // theta = c s / k with c = 2: 4 pi per helix turn.
  CHECK_NEAR(r.col("theta"), VectorXd(2.0 / kK * s), tests::kRoundoff);

  // Closed-form extremes (a -+ 2l)/k against SPEC's printed values.
  CHECK(std::abs((kA - 2 * kL0) / kK - 0.03117) <= kHalf5);
  CHECK(std::abs((kA + 2 * kL0) / kK - 0.42082) <= kHalf5);

  const double s_end = 2.0 * kPi * kK;
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    // Wheel paths: reference to roundoff, simulated to A.4's tolerance.
    const VectorXd x_want = over_s(s, [&](double x) { return wheel_c2(i, x).real(); });
    const VectorXd y_want = over_s(s, [&](double x) { return wheel_c2(i, x).imag(); });
    CHECK_NEAR(wcol(r, "x", i, "_ref"), x_want, tests::kRoundoff);
    CHECK_NEAR(wcol(r, "y", i, "_ref"), y_want, tests::kRoundoff);
    CHECK_NEAR(wcol(r, "x", i), x_want, kSimTol);
    CHECK_NEAR(wcol(r, "y", i), y_want, kSimTol);
    // Closed curve: the last row is s_end - s_last (1.25e-4 m) before the turn ends, where
    // the wheel moves at most max u_i/U = 0.42082 m per metre of s.
    const VectorXd x = wcol(r, "x", i), y = wcol(r, "y", i);
    CHECK(std::hypot(x[n - 1] - x[0], y[n - 1] - y[0]) <=
          (s_end - s[n - 1]) * 0.42082 + kRk4Validation);

    // Speed ratio: closed form on every row (kinematics vs closed form, A.1) and SPEC's range
    // (5 decimals; sampled extremes with their sampling error). The three wheels share it,
    // shifted in s by the module angle.
    const VectorXd ratio = wcol(r, "u", i) / kU;
    CHECK_NEAR(ratio, over_s(s, [&](double x) { return ratio_c2(i, x); }), kKinTol);
    check_printed_min("u_i/U", sampled_min(ratio), 0.03117, kHalf5);
    check_printed_max("u_i/U", sampled_max(ratio), 0.42082, kHalf5);
  }
}

TEST_CASE(
    "Fig. 5.16: helix c = 2 steering angles: phi_i(0) = (1.32884, 2.28226, 0.53151), "
    "world angle +2 pi and body-frame angle -2 pi over the turn, phidot_i in [-1.2785, "
    "0.3563]") {
  const tests::Run& r = helix_c2_run();
  const VectorXd t = r.col("t"), s = r.col("s");
  const double phi0_spec[3] = {1.32884, 2.28226, 0.53151};
  const double t_end = helix_t_end(kC);
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    CHECK(std::abs(phi_c2(i, 0.0) - phi0_spec[i - 1]) <= kHalf5);

    const VectorXd phi = wcol(r, "phi", i);
    const VectorXd phi_want = over_s(s, [&](double x) { return phi_c2(i, x); });
    CHECK_NEAR(wcol(r, "phi", i, "_ref"), phi_want, tests::kRoundoff);
    CHECK_NEAR(phi, phi_want, kSimTol);
    // phi_i(0) against SPEC's printed value: a fact of diagrams/cobot/facts_ch5.json (report.facts).

    // Over the whole turn (t_end, 2.5e-4 s after the last row): world angle +2 pi exactly,
    // body-frame angle -2 pi (theta turns by 4 pi). The end value is extrapolated from the
    // last row with its logged rate; the tolerance is the extrapolation bound plus A.4's.
    const VectorXd phidot = wcol(r, "phidot", i);
    const Extrapolated world = extrapolate(t, phi, phidot, t_end);
    INFO("world change " << world.value - phi[0] << " +- " << world.error);
    CHECK(std::abs(world.value - phi[0] - 2.0 * kPi) <= world.error + kRk4Validation);
    const VectorXd phi_c = wcol(r, "phi", i, "_c");
    const Extrapolated body = extrapolate(t, phi_c, VectorXd(phidot - r.col("theta_dot")), t_end);
    INFO("body-frame change " << body.value - phi_c[0] << " +- " << body.error);
    CHECK(std::abs(body.value - phi_c[0] + 2.0 * kPi) <= body.error + kRk4Validation);

    // Steering-rate range (4 decimals; the same for every wheel, shifted in s).
    check_printed_min("phidot_i", sampled_min(phidot), -1.2785, kHalf4);
    check_printed_max("phidot_i", sampled_max(phidot), 0.3563, kHalf4);
  }
  CHECK(2.0 * kL0 < kA);  // the winding-number condition of SPEC's Fig 5.16 fact
}

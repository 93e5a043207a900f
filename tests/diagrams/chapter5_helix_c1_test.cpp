// Figure regressions of E-5.4.1 run a, helix with fixed size and c = 1 (SPEC 5.3; Fig.
// 5.12-5.14), diagrams/cobot/exp_5_4_1_helix_fixed_c1.xml. Fig. 5.12 (the helix reference) is
// also checked on the c = 2 run, whose |kappaN| SPEC prints too. Expected values are SPEC's
// printed numbers or closed forms typed here.
//
// Closed form for c = 1 (SPEC 6, Fig 5.13 [D]): theta = s/k equals the polar angle p = s/k of
// the centre, so the robot turns rigidly about the origin and wheel i runs on the circle
// r_i = e^{jp} (a + l e^{j alpha_i}) of radius rho_i = |a + l e^{j alpha_i}|, with speed ratio
// u_i/U = rho_i/k, world steering angle phi_i = p + pi/2 + arg(a + l e^{j alpha_i}) and
// constant body-frame angle phi_i^C = phi_i - theta.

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

const double kC = 1.0;
const double kK = helix_k(kC);  // 1.10240 m

// a + l e^{j alpha_i}: the wheel's position at s = 0 (theta = 0) as a complex number.
cplx wheel_at_start(int i) {
  return kA + kL0 * std::polar(1.0, kAlpha[i - 1]);
}

}  // namespace

TEST_CASE(
    "E-5.4.1 helix c = 1, fixed size: the dissertation's validation r_i,s = r_i,r and "
    "phi_i = unwrap(atan2) (RK4, 1 ms, SPEC A.4)") {
  const Validation v =
      check_experiment("E-5.4.1 c = 1 RK4", helix_c1_run(), helix_t_end(kC), kValidation);
  CHECK(v.max_position < kRk4Validation);  // SPEC A.4: 4.6e-15 m, 3.4e-13 rad; tolerance 1e-9
  CHECK(v.max_angle < kRk4Validation);
}

TEST_CASE(
    "Fig. 5.12: helix reference: XY projection on the circle of radius 0.464 about the "
    "origin, theta = c s/k, |kappaN| = a/k^2 (0.38180 for c = 1, 0.11008 for c = 2), "
    "kappaN_3 = 0 and pointing to the axis, |T| = 1") {
  // Printed a/k^2 (SPEC 2.11 table / Fig 5.12): 5 decimals.
  CHECK(std::abs(kA / (helix_k(1.0) * helix_k(1.0)) - 0.38180) <= kHalf5);
  CHECK(std::abs(kA / (helix_k(2.0) * helix_k(2.0)) - 0.11008) <= kHalf5);

  for (const double c : {1.0, 2.0}) {
    INFO("c = " << c);
    const tests::Run& r = (c == 1.0) ? helix_c1_run() : helix_c2_run();
    const double k = helix_k(c);
    const VectorXd s = r.col("s");
    const auto n = s.size();
    const VectorXd R1 = r.col("R[1]"), R2 = r.col("R[2]"), R3 = r.col("R[3]");
    const VectorXd T1 = r.col("T[1]"), T2 = r.col("T[2]"), T3 = r.col("T[3]");
    const VectorXd N1 = r.col("kN[1]"), N2 = r.col("kN[2]"), N3 = r.col("kN[3]");
    // Every check below is closed-form algebra of S-58 (roundoff).
    // Start R(0) = [0.464, 0, 0] (SPEC 5.1), T(0) = [0, a/k, c/k], kappaN(0) = [-a/k^2, 0, 0]
    // (ER-10).
    CHECK_NEAR(Eigen::Vector3d(R1[0], R2[0], R3[0]), Eigen::Vector3d(kA, 0, 0), tests::kRoundoff);
    CHECK_NEAR(Eigen::Vector3d(T1[0], T2[0], T3[0]), Eigen::Vector3d(0, kA / k, c / k),
               tests::kRoundoff);
    CHECK_NEAR(Eigen::Vector3d(N1[0], N2[0], N3[0]), Eigen::Vector3d(-kA / (k * k), 0, 0),
               tests::kRoundoff);
    // The centre columns are the first two components of R.
    CHECK_NEAR(r.col("X"), R1, tests::kExact);
    CHECK_NEAR(r.col("Y"), R2, tests::kExact);
    // XY projection: circle of radius a about the origin.
    CHECK_NEAR(hypot(R1, R2), VectorXd::Constant(n, kA), tests::kRoundoff);
    // theta = R_3 / l_u = c s / k (l_u = 1).
    CHECK_NEAR(r.col("theta"), VectorXd(c / k * s), tests::kRoundoff);
    CHECK_NEAR(R3, VectorXd(c / k * s), tests::kRoundoff);
    // |T| = 1.
    const VectorXd T_norm =
        (T1.array().square() + T2.array().square() + T3.array().square()).sqrt();
    CHECK_NEAR(T_norm, VectorXd::Ones(n), tests::kRoundoff);
    // kappaN horizontal (exactly 0), of length a/k^2, pointing from the centre to the axis:
    // kappaN_xy = -(1/k^2) [X, Y]; perpendicular to T.
    CHECK_NEAR(N3, VectorXd::Zero(n), tests::kExact);
    CHECK_NEAR(hypot(N1, N2), VectorXd::Constant(n, kA / (k * k)), tests::kRoundoff);
    CHECK_NEAR(VectorXd(N1 + R1 / (k * k)), VectorXd::Zero(n), tests::kRoundoff);
    CHECK_NEAR(VectorXd(N2 + R2 / (k * k)), VectorXd::Zero(n), tests::kRoundoff);
    CHECK_NEAR(VectorXd(T1.cwiseProduct(N1) + T2.cwiseProduct(N2)), VectorXd::Zero(n),
               tests::kRoundoff);
  }
}

TEST_CASE(
    "Fig. 5.13: helix c = 1 paths: wheels on circles about the origin of radii (0.64500, "
    "0.50527, 0.30751) m, u_i/U = (0.58509, 0.45833, 0.27894), body-frame angle "
    "constant") {
  const tests::Run& r = helix_c1_run();
  const VectorXd s = r.col("s");
  const auto n = s.size();
  const double rho_spec[3] = {0.64500, 0.50527, 0.30751};
  const double ratio_spec[3] = {0.58509, 0.45833, 0.27894};
  const double curvature_spec[3] = {1.55038, 1.97915, 3.25194};  // 1/rho_i [1/m]
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const double rho = std::abs(wheel_at_start(i));
    CHECK(std::abs(rho - rho_spec[i - 1]) <= kHalf5);  // SPEC's numbers are the closed form
    CHECK(std::abs(rho / kK - ratio_spec[i - 1]) <= kHalf5);
    CHECK(std::abs(1.0 / rho - curvature_spec[i - 1]) <= kHalf5);

    // Simulated wheel: distance from the origin constant = rho_i on every row (A.4's 1e-9 on
    // the position bounds the radius error), so also within half a unit of SPEC's number.
    const VectorXd dist = hypot(wcol(r, "x", i), wcol(r, "y", i));
    CHECK_NEAR(dist, VectorXd::Constant(n, rho), kSimTol);
    CHECK_NEAR(dist, VectorXd::Constant(n, rho_spec[i - 1]), kPrinted5Tol);
    const VectorXd dist_ref = hypot(wcol(r, "x", i, "_ref"), wcol(r, "y", i, "_ref"));
    CHECK_NEAR(dist_ref, VectorXd::Constant(n, rho), tests::kRoundoff);

    // Speed ratio u_i/U = rho_i/k (kinematics output against the closed form, A.1).
    const VectorXd ratio = wcol(r, "u", i) / kU;
    CHECK_NEAR(ratio, VectorXd::Constant(n, rho / kK), kKinTol);
    CHECK_NEAR(ratio, VectorXd::Constant(n, ratio_spec[i - 1]), kPrinted5Tol);
    // Wheel curvature phidot_i / u_i = (dphi/dt)/(ds_i/dt) = 1/rho_i.
    const VectorXd curvature = wcol(r, "phidot", i).cwiseQuotient(wcol(r, "u", i));
    CHECK_NEAR(curvature, VectorXd::Constant(n, 1.0 / rho), kKinTol);

    // Body-frame steering angle constant (integral of phidot - thetadot, ~0 to roundoff):
    // its spread over the run stays within A.4's tolerance.
    const VectorXd phi_c = wcol(r, "phi", i, "_c");
    CHECK(phi_c.maxCoeff() - phi_c.minCoeff() <= kRk4Validation);
    CHECK_NEAR(VectorXd(wcol(r, "phidot", i) - r.col("theta_dot")), VectorXd::Zero(n), kKinTol);
  }
  // Wheel 3 is the inner one.
  CHECK(std::abs(wheel_at_start(3)) < std::abs(wheel_at_start(2)));
  CHECK(std::abs(wheel_at_start(2)) < std::abs(wheel_at_start(1)));
}

TEST_CASE(
    "Fig. 5.14: helix c = 1 steering angles: phi_i(0) = (1.41513, 1.97777, 1.23958), "
    "slope 0.90711 rad/m, +2 pi per turn, atan2 jumps +pi -> -pi once at s = (1.9033, "
    "1.2830, 2.0968) m") {
  const tests::Run& r = helix_c1_run();
  const VectorXd s = r.col("s");
  const auto n = s.size();
  const double phi0_spec[3] = {1.41513, 1.97777, 1.23958};
  const double jump_spec[3] = {1.9033, 1.2830, 2.0968};
  const double s_end = 2.0 * kPi * kK;  // one turn (P-5)

  CHECK(std::abs(1.0 / kK - 0.90711) <= kHalf5);  // slope dphi/ds = 1/k [rad/m]
  CHECK(std::abs(kU / kK - 0.45355) <= kHalf5);   // = 0.45355 rad/s
  for (int i = 1; i <= 3; ++i) {
    INFO("wheel " << i);
    const double phi0 = kPi / 2 + std::arg(wheel_at_start(i));
    CHECK(std::abs(phi0 - phi0_spec[i - 1]) <= kHalf5);
    CHECK(std::abs((kPi - phi0) * kK - jump_spec[i - 1]) <= kHalf4);

    const VectorXd phi = wcol(r, "phi", i), phi_ref = wcol(r, "phi", i, "_ref");
    // phi_i(s) = phi_i(0) + s/k: reference (unwrapped atan2) to roundoff, integrated to A.4's
    // tolerance.
    const VectorXd phi_want = VectorXd::Constant(n, phi0) + s / kK;
    CHECK_NEAR(phi_ref, phi_want, tests::kRoundoff);
    CHECK_NEAR(phi, phi_want, kSimTol);
    // phi_i(0) against SPEC's printed value: a fact of diagrams/cobot/facts_ch5.json (report.facts).
    // +2 pi per turn: the last row is (s_end - s_last) short of the turn, where the closed
    // form adds (s_end - s_last)/k.
    CHECK(std::abs(phi[n - 1] - phi[0] + (s_end - s[n - 1]) / kK - 2.0 * kPi) <= kRk4Validation);

    // Body-frame angle phi_i^C = phi_i(0) on every row (SPEC 6 Fig 5.14 [D]; theta(0) = 0).
    CHECK_NEAR(wcol(r, "phi", i, "_c"), VectorXd::Constant(n, phi0), kSimTol);

    // The wrapped atan2 jumps from +pi to -pi exactly once in the turn. The row change is
    // 0.005/k = 0.0045 rad, so every other step is small; at the jump the angle was within
    // one row change of +pi and lands within one row change of -pi.
    const VectorXd wrapped = wcol(r, "phi", i, "_atan2");
    const double row_change = kRowDs / kK;
    int jumps = 0, at = -1;
    for (Eigen::Index k = 1; k < n; ++k) {
      const double d = wrapped[k] - wrapped[k - 1];
      if (d < -kPi) {
        ++jumps;
        at = static_cast<int>(k);
      } else {
        CHECK(std::abs(d - row_change) <= kRound);  // closed form: s/k per row
      }
    }
    REQUIRE(jumps == 1);
    CHECK(wrapped[at - 1] > kPi - row_change - 1e-9);
    CHECK(wrapped[at] < -kPi + row_change + 1e-9);
    // The jump lies between rows at-1 and at; SPEC's printed s (4 decimals) must fall in
    // that interval, widened by half a unit of its last digit.
    INFO("jump between s = " << s[at - 1] << " and " << s[at]);
    CHECK(s[at - 1] - kHalf4 <= jump_spec[i - 1]);
    CHECK(jump_spec[i - 1] <= s[at] + kHalf4);
  }
}

// Figure regressions of E-7.3L, the prototype experiment on the straight line in simulation
// (SPEC 5.3; Fig. 7.6-7.11; Appendix B plant, P-7; diagrams/cobot/exp_7_3_line.xml), and the
// SPEC A.5 sign test of G3 on the line (the same file pushed 1 m, G3 = +10 and -10).
// Expected values: SPEC's printed numbers (Appendix B, A.5, section 6) compared with
// kClosedLoop = 1e-3 (SPEC C.3), or exact facts of the line S-57 (R = [0.464, s, 0],
// T = [0, 1, 0]: S-61 returns s_hat = Y exactly). SPEC's numbers about exp_7_3_line.xml as it is
// are facts of diagrams/cobot/facts_ch7.json, checked once by ctest report.facts; this file
// keeps the variants (1 m push, G3 = -10) and what is checked against closed forms.

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter7_runs.h"
#include "tests/support/tolerances.h"

namespace {

using namespace tests::chapter7;
using Eigen::VectorXd;

const tests::Tol kClosed{kClosedLoop, 0.0};
// SPEC 5.3 E-7.3L initial pose and size.
constexpr double kX0 = 0.4536, kY0 = 0.0113, kTheta0 = 0.0339, kL0 = 0.226, kLref = 0.2;

std::string col_i(const char* stem, int i, const char* suffix = "") {
  return stem + std::to_string(i) + suffix;
}

}  // namespace

TEST_CASE("E-7.3L: initial pose, initial errors (SPEC 5.3 [D]) and the push Y = Y0 + 0.1 t") {
  const tests::Run& r = line_run();
  require_completed("E-7.3L", r);
  const VectorXd t = r.col("t");
  CHECK_NEAR(t[t.size() - 1], 4.0, tests::kRoundoff);
  // q(0) = (0.4536, 0.0113, 0.0339, 0.226); the estimator at t = 0 is at the foot point
  // s_hat = Y0 (one S-61 step on the line is exact), so the errors (reference minus actual)
  // are dX = +0.0104, dY = 0, dtheta = -0.0339, dl = -0.026.
  CHECK_NEAR(r.col("X")[0], kX0, tests::kRoundoff);
  CHECK_NEAR(r.col("Y")[0], kY0, tests::kRoundoff);
  CHECK_NEAR(r.col("theta")[0], kTheta0, tests::kRoundoff);
  CHECK_NEAR(r.col("l")[0], kL0, tests::kRoundoff);
  CHECK_NEAR(r.col("s_hat")[0], kY0, tests::kRoundoff);
  // The initial errors dX = +0.0104, dtheta = -0.0339, dY = 0, dl = -0.026 are facts of
  // diagrams/cobot/facts_ch7.json (Fig. 7.6, 7.7), checked by ctest report.facts.
  CHECK_NEAR(r.col("l_err")[0], -(r.col("l_ref")[0] - r.col("l")[0]), tests::kRoundoff);
  // The push (P-8): U_push = 0.1 m/s; on the line T = (0, 1, 0), so the plant's speed
  // U = T . R_dot = U_push gives Ydot = 0.1 exactly: Y = Y0 + 0.1 t, integrated by CVODE
  // (a constant rate: only the error control's tolerance, solver_tol(1e-8, 1e-10)).
  CHECK_NEAR(r.col("U_push"), VectorXd::Constant(t.size(), kPush), tests::kExact);
  CHECK_NEAR(r.col("U"), VectorXd::Constant(t.size(), kPush), tests::kRoundoff);
  CHECK_NEAR(r.col("Y"), VectorXd(VectorXd::Constant(t.size(), kY0) + kPush * t),
             tests::solver_tol(1e-8, 1e-10));
}

TEST_CASE("E-7.3L after 0.4 m: the size has moved from 0.226 toward 0.2 (Fig. 7.11)") {
  // Appendix B's X = 0.4601, theta = 0.0130, l = 0.2072 at t = 4 s, and the residual size error,
  // are facts of diagrams/cobot/facts_ch7.json (Fig. 7.8, 7.11), checked by ctest report.facts.
  const tests::Run& r = line_run();
  require_completed("E-7.3L", r);
  const int k = row_at(r, 4.0);
  MESSAGE("E-7.3L at t = 4 s: X = " << r.col("X")[k] << ", theta = " << r.col("theta")[k]
                                    << ", l = " << r.col("l")[k]);
  CHECK(r.col("l")[k] < kL0 - 0.01);
}

TEST_CASE("Fig. 7.8: theta is brought toward the reference (half its start error after 0.4 m)") {
  // Y = Y_ref = s_hat at every row, X_ref = 0.464, theta_ref = 0, l_ref = 0.2 and X brought to
  // half its start error are facts of diagrams/cobot/facts_ch7.json (Fig. 7.6-7.8).
  const tests::Run& r = line_run();
  require_completed("E-7.3L", r);
  const int k = row_at(r, 4.0);
  CHECK(std::abs(r.col("theta")[k]) < 0.5 * kTheta0);
}

TEST_CASE("Fig. 7.9: body-frame angles are the world angles minus theta (S-67)") {
  const tests::Run& r = line_run();
  require_completed("E-7.3L", r);
  const VectorXd theta = r.col("theta");
  // SPEC 6 Fig. 7.9 [P-7][V]: the max deviations (0.061, 0.038, 0.073) of the world angles from
  // pi/2, the pi/2 reference and wheel 2 deviating least are facts of facts_ch7.json.
  double world[3], body[3];
  for (int i = 1; i <= 3; ++i) {
    CAPTURE(i);
    const VectorXd phi_w = r.col(col_i("phi", i, "_world"));
    const VectorXd phi_c = r.col(col_i("phi", i));
    // Body frame = world - theta (S-67; no wrapping needed: all angles near pi/2).
    CHECK_NEAR(phi_c, VectorXd(phi_w - theta), tests::kRoundoff);
    world[i - 1] = (phi_w.array() - kPi / 2).abs().maxCoeff();
    body[i - 1] = (phi_c.array() - kPi / 2).abs().maxCoeff();
  }
  MESSAGE("Fig. 7.9: max |phi_i - pi/2| world = (" << world[0] << ", " << world[1] << ", "
                                                   << world[2] << "), body frame = (" << body[0]
                                                   << ", " << body[1] << ", " << body[2] << ")");
}

TEST_CASE(
    "SPEC A.5, line G3 = +10 pushed 1 m: workspace X 0.4536 -> 0.4633, theta 0.0339 -> 0.0019") {
  const tests::Run& r = line_long_run();
  require_completed("E-7.3L pushed 10 s", r);
  const int k = row_at(r, 10.0);  // 1 m of push at 0.1 m/s
  const VectorXd s_hat = r.col("s_hat"), X = r.col("X"), th = r.col("theta");
  MESSAGE("E-7.3L pushed 1 m (t = 10 s): X = "
          << X[k] << ", theta = " << th[k] << "; at s_hat = 1 m: X = " << interpolate(s_hat, X, 1.0)
          << ", theta = " << interpolate(s_hat, th, 1.0));
  CHECK_NEAR(X[0], kX0, tests::kRoundoff);
  CHECK_NEAR(th[0], kTheta0, tests::kRoundoff);
  CHECK_NEAR(X[k], 0.4633, kClosed);
  CHECK_NEAR(th[k], 0.0019, kClosed);
  // The same experiment as exp_7_3_line.xml up to t = 4 s (only t_end differs): the step
  // sequence is the same (every 1 ms hit is a stop), so the rows agree to roundoff.
  const tests::Run& short_run = line_run();
  const int k4 = row_at(r, 4.0);
  for (const std::string c : {"X", "Y", "theta", "l", "phi1", "phi2", "phi3"}) {
    CAPTURE(c);
    CHECK_NEAR(r.col(c).head(k4 + 1), short_run.col(c), tests::Tol{1e-9, 0.0});
  }
}

TEST_CASE(
    "SPEC A.5 / Fig. 7.11, line G3 = +10: l = 0.1998 at s_hat = 0.5 m, min 0.1741 near s_hat = "
    "0.99 m") {
  // SPEC C.2: the line sizes of A.5 are quoted against the estimated arc length s_hat (= Y).
  const tests::Run& r = line_long_run();
  require_completed("E-7.3L pushed 10 s", r);
  const VectorXd s_hat = r.col("s_hat"), l = r.col("l");
  // Rows are 1 mm of s apart; linear interpolation errs by <= l'' h^2 / 8 ~ 0.26 * 1e-6 / 8.
  const double l_half = interpolate(s_hat, l, 0.5);
  // Where l first reaches 0.2 (quarter period 0.497 m of e'' = -G3 e, SPEC 2.12).
  double s_cross = -1.0;
  for (Eigen::Index k = 0; k + 1 < l.size(); ++k)
    if (l[k] > 0.2 && l[k + 1] <= 0.2) {
      s_cross = s_hat[k] + (0.2 - l[k]) * (s_hat[k + 1] - s_hat[k]) / (l[k + 1] - l[k]);
      break;
    }
  Eigen::Index k_min = 0;
  l.minCoeff(&k_min);
  MESSAGE("G3 = +10: l(s_hat = 0.5) = " << l_half << "; l = 0.2 first at s_hat = " << s_cross
                                        << "; min l = " << l[k_min] << " at s_hat = "
                                        << s_hat[k_min] << " (t = " << r.col("t")[k_min] << ")");
  CHECK_NEAR(l_half, 0.1998, kClosed);
  // "reaches 0.2 near s = 0.50": half a unit of the printed 0.50 plus 5 mm (the crossing
  // moves by dl / l' = 1e-3 / 0.08 = 1.2 cm per 1e-3 of level; C.3 quotes 1e-5 m).
  CHECK(std::abs(s_cross - 0.50) <= 0.01);
  CHECK_NEAR(l[k_min], 0.1741, kClosed);
  // The minimum is flat (l'' = G3 |e| = 0.26 1/m): its abscissa, printed 0.99, to 1 cm.
  CHECK(std::abs(s_hat[k_min] - 0.99) <= 0.01);
  CHECK(k_min < l.size() - 1);  // an interior minimum: the size turns back up (undamped)
}

TEST_CASE(
    "SPEC A.5 / ER-16, line G3 = -10: the size diverges, l = 0.2614 at s_hat = 0.5 m, 0.456 after "
    "1 m of push") {
  // Abscissae: SPEC C.2 says the line sizes of A.5 are quoted against s_hat. That holds for
  // 0.2614 (at s_hat = 0.5 m; after 0.5 m of push, s_hat = 0.5113 m, l is 0.2634), but not for
  // 0.456: at s_hat = 1 m the size is 0.448, and 0.456 is reached after 1 m of push
  // (t = 10 s, s_hat = 1.0113 m; the diverging size grows by sqrt(G3) e = 0.8 per metre there,
  // so the 11.3 mm offset is worth 9e-3). Both abscissae are reported; each printed number is
  // checked where it holds.
  const tests::Run& r = line_long_g3_minus_run();
  require_completed("E-7.3L G3 = -10 pushed 10 s", r);
  const VectorXd s_hat = r.col("s_hat"), l = r.col("l");
  const int k10 = row_at(r, 10.0);
  const double l_half = interpolate(s_hat, l, 0.5), l_one = interpolate(s_hat, l, 1.0);
  MESSAGE("G3 = -10: l(s_hat = 0.5) = "
          << l_half << ", l(s_hat = 1) = " << l_one << "; after 0.5 m of push (t = 5 s) l = "
          << l[row_at(r, 5.0)] << ", after 1 m (t = 10 s) l = " << l[k10]);
  CHECK_NEAR(l_half, 0.2614, kClosed);
  // 0.456 is printed with three decimals: half a unit (5e-4) on top of kClosedLoop.
  CHECK_NEAR(l[k10], 0.456, tests::Tol{kClosedLoop + 5e-4, 0.0});
  // Diverging: after the start the size only grows, away from l_ref = 0.2 (e'' = +10 e).
  const int k = row_at(r, 1.0);
  for (Eigen::Index j = k; j + 1 < l.size(); ++j) {
    if (!(l[j + 1] > l[j])) {
      INFO("l stops growing at row " << j);
      CHECK(l[j + 1] > l[j]);
      break;
    }
  }
  CHECK(l[k10] > 2.0 * 0.2);  // more than twice the reference after 1 m
}

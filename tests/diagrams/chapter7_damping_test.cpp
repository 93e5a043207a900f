// The resize loop with the printed law (6.5) against the damped variant
// (diagrams/cobot/exp_7_3_line_resize_damping.xml: E-7.3L pushed 2 m, G3 = 10, damping
// G4 = 2 sqrt(G3), not in the dissertation). SPEC 2.12: with (6.5) alone the size error obeys
// e'' + (G3/L^2) e = 0 in s, an undamped oscillation; with the damping term
// e'' + (G4/L) e' + (G3/L^2) e = 0 is critically damped for G4 = 2 sqrt(G3).

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter7_runs.h"
#include "tests/support/tolerances.h"

namespace {

using namespace tests::chapter7;
using Eigen::VectorXd;

constexpr double kThreshold = 1e-3;  // 1 mm (m, and rad with l_u = 1 for theta)
constexpr double kG3 = 10.0;
constexpr double kE0 = 0.226 - 0.2;  // initial size error [m], SPEC 5.3

// Linearised prediction (SPEC 2.12 with the damping term, L = 1): the critically damped
// e(s) = e0 (1 + w s) exp(-w s), w = sqrt(G3), with e'(0) = 0 (the initial steering angles are
// the nominal ones of Appendix B: the robot starts with l' = 0). Distance where |e| = 1 mm
// for good (e decreases monotonically), by bisection.
double critically_damped_settling() {
  const double w = std::sqrt(kG3);
  double lo = 0.0, hi = 5.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (kE0 * (1.0 + w * mid) * std::exp(-w * mid) > kThreshold ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Push distance of row k: U_push = 0.1 m/s from t = 0.
double pushed(const tests::Run& r, int k) {
  return kPush * r.col("t")[k];
}

}  // namespace

TEST_CASE(
    "Resize damping: the printed law (6.5) leaves an undamped size error, |l_err| never stays "
    "below 1 mm") {
  const tests::Run& r = damping_run();
  require_completed("resize damping", r);
  const VectorXd t = r.col("t");
  CHECK_NEAR(t[t.size() - 1], 20.0, tests::kRoundoff);  // 2 m at 0.1 m/s
  const VectorXd e = r.col("l_err_printed");
  CHECK_NEAR(e, VectorXd(r.col("l_printed").array() - 0.2), tests::kRoundoff);
  CHECK_NEAR(e[0], kE0, tests::kRoundoff);
  CHECK(settles_below(e, kThreshold) == -1);
  // Undamped: over the second metre (half a period 2 pi / sqrt(G3) = 1.987 m) the error still
  // swings with nearly the initial amplitude 0.026 m (a damped loop would be far below 1 mm).
  const int k1 = row_at(r, 10.0);
  const double swing = e.tail(e.size() - k1).cwiseAbs().maxCoeff();
  MESSAGE("printed (6.5): max |l_err| over the second metre = " << swing << " m");
  CHECK(swing > 0.8 * kE0);
}

TEST_CASE(
    "Resize damping G4 = 2 sqrt(G3): |l_err| falls below 1 mm and stays there, distances "
    "reported") {
  const tests::Run& r = damping_run();
  require_completed("resize damping", r);
  const double predicted = critically_damped_settling();
  struct Variant {
    const char* name;
    const char* suffix;
  };
  const Variant variants[] = {{"printed (6.5)", "printed"}, {"damped G4 = 2 sqrt(G3)", "damped"}};
  int l_row[2] = {-1, -1}, pose_row[2] = {-1, -1};
  for (int v = 0; v < 2; ++v) {
    const std::string sfx = variants[v].suffix;
    const VectorXd l_err = r.col("l_err_" + sfx);
    // Position error on the line: the reference at s_hat is (0.464, Y, 0) exactly (S-61 on
    // S-57 returns s_hat = Y; rows are sample hits), so |dR| = |(X - 0.464, 0, theta)|.
    const VectorXd X = r.col("R_" + sfx + "[1]"), th = r.col("R_" + sfx + "[3]");
    CHECK_NEAR(r.col("R_" + sfx + "[2]"), r.col("s_hat"), tests::kRoundoff);
    VectorXd pose(X.size());
    for (Eigen::Index k = 0; k < X.size(); ++k) pose[k] = std::hypot(X[k] - kA, th[k]);
    l_row[v] = settles_below(l_err, kThreshold);
    pose_row[v] = settles_below(pose, kThreshold);
    MESSAGE(std::string(variants[v].name)
            << ": |l_err| < 1 mm for good from "
            << (l_row[v] < 0 ? std::string("never (not within 2 m)")
                             : std::to_string(pushed(r, l_row[v])) + " m")
            << " of push; |(X, Y, theta) - ref| < 1 mm for good from "
            << (pose_row[v] < 0 ? std::string("never (not within 2 m)")
                                : std::to_string(pushed(r, pose_row[v])) + " m")
            << "; final |l_err| = " << std::abs(l_err[l_err.size() - 1]) << " m");
  }
  MESSAGE("linearised critically damped prediction (e'(0) = 0): |l_err| < 1 mm from " << predicted
                                                                                      << " m");
  CHECK(l_row[0] == -1);  // printed: never
  REQUIRE(l_row[1] > 0);  // damped: settles within the 2 m push
  // The workspace loop (G1 = 50, G2 = 20: overdamped, 1/e distance 0.34 m) settles in both.
  CHECK(pose_row[0] > 0);
  CHECK(pose_row[1] > 0);
  // The damped size error follows the linearised critically damped law: its settling distance
  // is within 0.1 m of the prediction (the coupling with the decaying workspace error, ~3 cm
  // at the start, is what the linear law leaves out).
  CHECK(std::abs(pushed(r, l_row[1]) - predicted) < 0.1);
}

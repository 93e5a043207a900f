// E-7.3L with the Fig. 7.5 steering inner loop instead of ideal steering
// (diagrams/cobot/exp_7_3_line_steering_loop.xml; closed_loop_7_3_steering_loop.xml): each
// body-frame steering angle is measured through the Fig. 7.2 chain (2000-count encoder behind
// a 1:10 belt, 20 ms first-order low-pass, backward difference at 1 ms) and a PID drives a
// first-order steering motor. Encoder, filter, gains and motor are proposals (ER-30), so only
// robust properties are asserted; the measured numbers are reported with MESSAGE.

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

// Encoder resolution at the steering joint: 2 pi / (2000 counts * 10) = 3.14e-4 rad, and the
// low-pass time constant 20 ms (fig_7_2_feedback_signal.xml defaults, P-6).
const double kQuantum = 2.0 * kPi / (2000.0 * 10.0);
constexpr double kFilterTau = 0.02;

}  // namespace

TEST_CASE("Steering loop: the run completes and reaches the Appendix B results of the ideal run") {
  const tests::Run& r = steering_loop_run();
  require_completed("E-7.3L steering loop", r);
  const tests::Run& ideal = line_run();
  require_completed("E-7.3L", ideal);
  REQUIRE(r.col("t").size() == ideal.col("t").size());
  const int k = row_at(r, 4.0);
  // The steering loop only changes how well the wheels follow the commanded angles; the
  // kinematic result (Appendix B, which assumes ideal steering) stays within kClosedLoop.
  CHECK_NEAR(r.col("X")[k], 0.4601, tests::Tol{kClosedLoop, 0.0});
  CHECK_NEAR(r.col("theta")[k], 0.0130, tests::Tol{kClosedLoop, 0.0});
  CHECK_NEAR(r.col("l")[k], 0.2072, tests::Tol{kClosedLoop, 0.0});
  for (const std::string c : {"X", "Y", "theta", "l"}) {
    const double d = (r.col(c) - ideal.col(c)).cwiseAbs().maxCoeff();
    MESSAGE("steering loop vs ideal steering: max |" << c << " difference| = " << d);
    CHECK(d < kClosedLoop);
  }
}

TEST_CASE(
    "Steering loop, Fig. 7.10: measured body rates follow the commanded ones on average for t > "
    "0.5 s") {
  // The measured rate is the backward difference of the filtered encoder angle: one count
  // (q = 3.1e-4 rad) entering the 20 ms filter makes a rate bump of height q / tau =
  // 0.0157 rad/s decaying with tau, so the quantisation noise on the measured rate is of that
  // order. Bounds: the mean absolute difference stays below q / tau (noise, no systematic
  // lag); the mean signed difference, (change of the filtered angle - change of the angle
  // reference) / 3.5 s, is bounded by twice the angle tracking error (a few mrad, next test)
  // over 3.5 s: below 1e-3 rad/s.
  const tests::Run& r = steering_loop_run();
  require_completed("E-7.3L steering loop", r);
  const VectorXd t = r.col("t");
  const int first = row_at(r, 0.5) + 1;
  const int n = static_cast<int>(t.size()) - first;
  for (int i = 1; i <= 3; ++i) {
    CAPTURE(i);
    const VectorXd cmd = r.col("phidot" + std::to_string(i)).tail(n);
    const VectorXd meas = r.col("phidot" + std::to_string(i) + "_meas").tail(n);
    const double mean_abs = (meas - cmd).cwiseAbs().mean();
    const double mean = (meas - cmd).mean();
    MESSAGE("wheel " << i << ", t > 0.5 s: mean |phidot_meas - phidot_cmd| = " << mean_abs
                     << " rad/s, mean difference = " << mean
                     << " rad/s, mean |phidot_cmd| = " << cmd.cwiseAbs().mean()
                     << ", max |difference| = " << (meas - cmd).cwiseAbs().maxCoeff());
    CHECK(mean_abs < kQuantum / kFilterTau);
    CHECK(std::abs(mean) < 1e-3);
  }
}

TEST_CASE("Steering loop: the motor angles stay within a few mrad of the ideal-steering angles") {
  // Sources of the difference: encoder quantisation (3.1e-4 rad), the 20 ms filter lag
  // (tau |phidot|) compensated by the loop only in part, and the motor lag. 5 mrad is "a few".
  const tests::Run& r = steering_loop_run();
  const tests::Run& ideal = line_run();
  require_completed("E-7.3L steering loop", r);
  require_completed("E-7.3L", ideal);
  const int first = row_at(r, 0.5);
  for (int i = 1; i <= 3; ++i) {
    CAPTURE(i);
    const std::string c = "phi" + std::to_string(i);
    const VectorXd d = (r.col(c) - ideal.col(c)).cwiseAbs();
    MESSAGE("wheel " << i << ": max |phi_loop - phi_ideal| = " << d.maxCoeff()
                     << " rad (over t > 0.5 s: " << d.tail(d.size() - first).maxCoeff() << ")");
    CHECK(d.maxCoeff() < 5e-3);
  }
}

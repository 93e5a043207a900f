// Mixed continuous / discrete simulation of E-7.3L (diagrams/cobot/exp_7_3_line.xml): the
// continuous plant (Appendix B) with the controller sampled every 1 ms, integrated by CVODE
// with the experiment's own settings (BDF, rtol 1e-8, atol 1e-10) and by fixed-step RK4 at
// 0.1 ms, both logged every 0.5 ms so that every sample interval has a row in its middle.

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

constexpr int kHits = 4001;  // t = 0, 1 ms, ..., 4 s

struct Named {
  const char* name;
  const tests::Run& (*run)();
};
const Named kRuns[] = {{"CVODE BDF rtol 1e-8 atol 1e-10", &line_fine_cvode_run},
                       {"RK4 h = 0.1 ms", &line_fine_rk4_run}};

}  // namespace

TEST_CASE(
    "E-7.3L CVODE and RK4: sample hits exact, rows every 0.5 ms, held signals change only at k "
    "ms") {
  for (const Named& n : kRuns) {
    const tests::Run& r = n.run();
    require_completed(n.name, r);
    const std::string name = n.name;
    CAPTURE(name);
    const VectorXd t = r.col("t");
    REQUIRE(t.size() == 2 * (kHits - 1) + 1);
    const VectorXd k = VectorXd::LinSpaced(t.size(), 0.0, t.size() - 1.0);
    CHECK_NEAR(t, VectorXd(kFineRowDt * k), tests::kRoundoff);
    // One controller rate (1 ms): every hit from 0 to 4 s inclusive, none lost or doubled.
    CHECK(r.result.stats.discrete_hits == kHits);
    // Rows 2j (t = j ms, a hit) and 2j + 1 (half a period later): the held outputs of the
    // sampled controller are bit-identical within the interval; the continuous plant moves.
    for (const std::string c :
         {"s_hat", "phidot1", "phidot2", "phidot3", "X_ref", "Y_ref", "theta_ref", "phi1_ref"}) {
      CAPTURE(c);
      const VectorXd y = r.col(c);
      int moved_inside = 0, changed_at_hit = 0;
      for (int j = 0; j + 1 < kHits; ++j) {
        if (y[2 * j + 1] != y[2 * j])
          ++moved_inside;
        if (j + 2 < kHits && y[2 * j + 2] != y[2 * j + 1])
          ++changed_at_hit;
      }
      CHECK(moved_inside == 0);
      if (c == "s_hat") {
        // On the line s_hat = Y (S-61), and Y grows 0.1 mm per sample: it changes at every hit.
        CHECK(changed_at_hit == kHits - 2);
      }
      if (c == "phidot1")
        MESSAGE(name << ": phidot1 changes at " << changed_at_hit << " of " << kHits - 2
                     << " hits");
    }
    // The continuous states move inside every interval (Ydot = U_push = 0.1 m/s).
    const VectorXd Y = r.col("Y");
    int frozen = 0;
    for (int j = 0; j + 1 < kHits; ++j)
      if (!(Y[2 * j + 1] > Y[2 * j]))
        ++frozen;
    CHECK(frozen == 0);
  }
}

TEST_CASE(
    "E-7.3L: CVODE (the experiment's settings) agrees with RK4 at 0.1 ms to 2e-5 at every row") {
  // Both integrate the same piecewise-smooth ODE: between hits the held controller outputs
  // are constant, so the plant RHS is smooth and both solvers restart at every hit. RK4 at
  // h = 0.1 ms has local error ~h^5 |q^(5)|: negligible here (its result does not change when
  // h is 0.5 ms instead: measured ~1e-14 on every logged state). The difference
  // is CVODE's global error: each of its ~12000 steps (3 per sample) keeps the local error
  // below rtol |y| + atol ~ 1.6e-8 (|phi| <= 1.6 rad); the closed loop over 4 s neither
  // amplifies nor damps them much, so they add up like a random walk, sqrt(12000) * 1.6e-8
  // = 2e-6, and at worst linearly, 2e-4. Tolerance 2e-5: 10x the random-walk estimate.
  const tests::Run& cv = line_fine_cvode_run();
  const tests::Run& rk = line_fine_rk4_run();
  require_completed("CVODE", cv);
  require_completed("RK4", rk);
  const tests::Tol tol{2e-5, 0.0};
  for (const std::string c :
       {"X", "Y", "theta", "l", "phi1", "phi2", "phi3", "phi1_world", "phi2_world", "phi3_world",
        "s_hat", "phidot1", "phidot2", "phidot3"}) {
    CAPTURE(c);
    const VectorXd a = cv.col(c), b = rk.col(c);
    REQUIRE(a.size() == b.size());
    MESSAGE("max |CVODE - RK4| of " << c << " = " << (a - b).cwiseAbs().maxCoeff());
    CHECK_NEAR(a, b, tol);
  }
  // The experiment's own output step (0.01 s) gives the same rows as the 0.5 ms log: the
  // dense output and the stops at hits do not depend on the output times (to the same 2e-5).
  const tests::Run& own = line_run();
  require_completed("E-7.3L", own);
  for (const std::string c : {"X", "theta", "l", "phi1"}) {
    CAPTURE(c);
    const VectorXd coarse = own.col(c), fine = cv.col(c);
    VectorXd sub(coarse.size());
    for (Eigen::Index k = 0; k < coarse.size(); ++k) sub[k] = fine[20 * k];
    CHECK_NEAR(coarse, sub, tol);
  }
}

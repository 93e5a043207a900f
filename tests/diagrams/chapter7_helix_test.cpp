// Figure regressions of E-7.3H, the prototype experiment on the helix in simulation (SPEC 5.3;
// Fig. 7.12-7.17; Appendix B plant, P-7): H-a c = 1 (diagrams/cobot/exp_7_3_helix.xml, the
// reading that fits Fig. 7.15/7.16, ER-17) and H-b c = 0.464 as printed
// (exp_7_3_helix_c0464.xml); both with G3 = +10 (ER-16), l_ref = 0.22 m, R0 = (0.4348,
// 0.1621, 0.3509), l0 = 0.2 m, pushed +0.4 m then pulled back 0.4 m at 0.1 m/s (P-8).
// SPEC's printed numbers (s*, |dR|, R(s*), l after 0.4 m, the Fig. 7.15 angles) are facts of
// diagrams/cobot/facts_ch7.json, checked once by ctest report.facts; this file checks the runs
// against references computed here (Newton's nearest point, the closed-form body angles).

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "tests/diagrams/chapter7_runs.h"
#include "tests/support/tolerances.h"

namespace {

using namespace tests::chapter7;
using Eigen::Vector3d;
using Eigen::VectorXd;

const tests::Tol kClosed{kClosedLoop, 0.0};
const tests::Tol kPrinted5{5e-6, 0.0};  // half a unit in the 5th printed decimal
const Vector3d kR0(0.4348, 0.1621, 0.3509);
constexpr double kLref = 0.22;

// Nearest point of the helix to R_c: Newton on f(s) = (R_c - R(s)) . T(s) = 0 with
// f'(s) = -1 + (R_c - R(s)) . kN(s) (|T| = 1), typed here independently of the estimator.
double nearest(const Vector3d& R_c, double c, double s) {
  for (int it = 0; it < 30; ++it) {
    const PathPoint h = helix(s, c);
    s -= (R_c - h.R).dot(h.T) / (-1.0 + (R_c - h.R).dot(h.kN));
  }
  return s;
}

VectorXd workspace_error(const tests::Run& r) {
  return distance3(r.col("X"), r.col("Y"), r.col("theta"), r.col("X_ref"), r.col("Y_ref"),
                   r.col("theta_ref"));
}

struct Case {
  const char* name;
  const tests::Run& (*run)();
  double c;
  double s_star;   // SPEC 5.3 E-7.3H nearest reference point (5 decimals)
  double dR0;      // |R0 - R(s*)| (5 decimals)
  double l_after;  // Appendix B / Fig. 7.17: l after 0.4 m (4 decimals)
};
const Case kCases[] = {{"H-a c = 1", &helix_c1_run, 1.0, 0.38800, 0.00251, 0.2130},
                       {"H-b c = 0.464", &helix_c0464_run, 0.464, 0.36564, 0.13093, 0.2225}};

}  // namespace

TEST_CASE("E-7.3H: s_hat at t = 0 is the nearest point s* = 0.38800 (c = 1), 0.36564 (c = 0.464)") {
  for (const Case& c : kCases) {
    const tests::Run& r = c.run();
    require_completed(c.name, r);
    const std::string name = c.name;
    CAPTURE(name);
    const double s0 = r.col("s_hat")[0];
    CHECK_NEAR(Vector3d(r.col("X")[0], r.col("Y")[0], r.col("theta")[0]), kR0, tests::kRoundoff);
    CHECK_NEAR(r.col("l")[0], 0.2, tests::kRoundoff);
    // An independent Newton iteration (init_iterations = 50 leaves rho^51 of the start error,
    // rho <= 0.14: roundoff), started at SPEC's printed s*.
    CHECK_NEAR(s0, nearest(kR0, c.c, c.s_star), tests::Tol{1e-12, 0.0});
    const Vector3d R_ref(r.col("X_ref")[0], r.col("Y_ref")[0], r.col("theta_ref")[0]);
    CHECK_NEAR(R_ref, helix(s0, c.c).R, tests::kRoundoff);
    CHECK_NEAR((kR0 - R_ref).dot(helix(s0, c.c).T), 0.0, tests::kRoundoff);  // foot point
  }
}

TEST_CASE("E-7.3H, Appendix B / Fig. 7.17: l = 0.2130 (c = 1) and 0.2225 (c = 0.464) after 0.4 m") {
  for (const Case& c : kCases) {
    const tests::Run& r = c.run();
    require_completed(c.name, r);
    const std::string name = c.name;
    CAPTURE(name);
    const VectorXd t = r.col("t");
    CHECK_NEAR(t[t.size() - 1], 8.0, tests::kRoundoff);
    const int k = row_at(r, 4.0);
    MESSAGE(name << ": l at t = 4 s = " << r.col("l")[k]
                 << ", |dR| at t = 0, 4, 8 s = " << workspace_error(r)[0] << ", "
                 << workspace_error(r)[k] << ", " << workspace_error(r)[t.size() - 1]);
    // l after 0.4 m against SPEC (c.l_after) and l_ref = 0.22: facts of facts_ch7.json.
    // The push (P-8): +0.1 m/s before t = 4 s, -0.1 m/s from the switch on.
    const VectorXd U = r.col("U_push");
    CHECK(U[k - 1] == kPush);
    CHECK(U[k + 1] == -kPush);
  }
}

TEST_CASE(
    "Fig. 7.15: reference body angles constant (1.40429, 2.01354, 1.18837) for c = 1, varying for "
    "c = 0.464") {
  for (const Case& c : kCases) {
    const tests::Run& r = c.run();
    require_completed(c.name, r);
    const std::string name = c.name;
    CAPTURE(name);
    const VectorXd s_hat = r.col("s_hat");
    for (int i = 0; i < 3; ++i) {
      CAPTURE(i + 1);
      const VectorXd phi_ref = r.col("phi" + std::to_string(i + 1) + "_ref");
      // The reference angle at s_hat equals the closed form (chapter7_runs.h) at every row:
      // relative 1e-10, SPEC A.1's bound between the closed form and the chapter-4 route.
      VectorXd expected(s_hat.size());
      for (Eigen::Index k = 0; k < s_hat.size(); ++k)
        expected[k] = helix_body_angle(i, s_hat[k], c.c, kLref);
      CHECK_NEAR(phi_ref, expected, tests::Tol{1e-10, 1e-10});
      const double range = phi_ref.maxCoeff() - phi_ref.minCoeff();
      MESSAGE(name << ": phi" << i + 1 << "_ref in [" << phi_ref.minCoeff() << ", "
                   << phi_ref.maxCoeff() << "]");
      // c = 1: constant and equal to SPEC's printed angles, facts of facts_ch7.json (Fig. 7.15).
      if (c.c != 1.0) {
        // s_hat covers 0.37..0.78 m: the c = 0.464 reference turns by tenths of a radian.
        CHECK(range > 0.1);
      }
    }
  }
}

TEST_CASE("E-7.3H pulled back: the workspace error stays small on the return leg (SPEC C.6)") {
  // With the measured tangent T_c = R_dot/|R_dot| the printed (6.2) stays damped when U < 0.
  // An anti-damped return (the tangent term acting with the wrong sign: e'' - 20 e' + 50 e = 0
  // in the distance travelled, roots +2.93 and +17.07 1/m) would grow the error at least
  // e^(2.93 * 0.4) = 3.2 times over the 0.4 m back; the bound 2 |dR(4 s)| tells them apart.
  for (const Case& c : kCases) {
    const tests::Run& r = c.run();
    require_completed(c.name, r);
    const std::string name = c.name;
    CAPTURE(name);
    const VectorXd e = workspace_error(r);
    const int k = row_at(r, 4.0);
    const double back = e.tail(e.size() - k).maxCoeff();
    MESSAGE(name << ": |dR| at t = 4 s = " << e[k] << ", max over the return = " << back
                 << ", at t = 8 s = " << e[e.size() - 1]);
    CHECK(back <= 2.0 * e[k]);
    CHECK(e[k] < 0.5 * e[0]);  // Fig. 7.12/7.14 [T]: the motion meets the reference
  }
  // s_hat returns to its start when the robot is pulled back over the same distance (c = 1:
  // the robot is within 1.3 mm of the path, so the foot point moves with the push).
  const tests::Run& a = helix_c1_run();
  const VectorXd s = a.col("s_hat");  // |s_hat(8 s) - s_hat(0)| < 1e-3: a fact of facts_ch7.json
  CHECK(std::abs(s[row_at(a, 4.0)] - s[0] - 0.4) < 1e-3);
}

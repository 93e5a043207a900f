// Tests of the chapter-6 feedback blocks (blocks/cobot/arc_length_estimator.*, feedback.*,
// registered in blocks/cobot/register_feedback.cpp): the arc-length estimator (6.1) = S-61,
// the workspace compensation (6.2) = S-62, the resize compensation (6.5) = S-65 with the
// optional damping term, and the measured tangent / resize signals of Fig. 6.5 (SPEC 2.12,
// 4.8, 4.9, A.6). Expected values are SPEC numbers, hand-worked arithmetic written out in the
// comments, or closed forms typed here (the helix S-58 and an independent Newton iteration);
// none comes from the code under test.

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "engine/loading/attributes.h"
#include "engine/infra/errors.h"
#include "engine/loading/expression.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

using Strings = std::vector<std::string>;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Raw = engine::Attributes::Raw;
constexpr double kPi = std::numbers::pi;
constexpr tests::Tol kPrinted6{5e-7, 0.0};  // half a unit in the 6th printed decimal (SPEC A.6)

void rejects(const std::string& type, const Raw& raw, const std::string& text) {
  CAPTURE(type);
  CAPTURE(text);
  CHECK_THROWS_WITH_AS(tests::make_block(type, raw), doctest::Contains(text.c_str()), engine::ParameterError);
}

// ---- the helix S-58, typed from SPEC 2.11 (a = 0.464 m) -----------------------------------
struct HelixPoint {
  Vector3d R, T, kN;
};
HelixPoint helix(double s, double c, double a = 0.464) {
  const double k = std::hypot(a, c), p = s / k;
  return {Vector3d(a * std::cos(p), a * std::sin(p), c * p),
          Vector3d(-(a / k) * std::sin(p), (a / k) * std::cos(p), c / k),
          Vector3d(-(a / k / k) * std::cos(p), -(a / k / k) * std::sin(p), 0.0)};
}

// Nearest point of the helix to R_c by Newton's method on
//   f(s) = -(1/2) d/ds |R_c - R(s)|^2 = (R_c - R(s)) . T(s) = 0,
//   f'(s) = -|T|^2 + (R_c - R(s)) . kN(s) = -1 + (R_c - R(s)) . kN(s).
// Quadratic convergence: 30 iterations from a start within the basin are far more than enough.
double nearest_helix_point(const Vector3d& R_c, double c, double s_start) {
  double s = s_start;
  for (int it = 0; it < 30; ++it) {
    const HelixPoint h = helix(s, c);
    const double f = (R_c - h.R).dot(h.T);
    const double df = -1.0 + (R_c - h.R).dot(h.kN);
    s -= f / df;
  }
  return s;
}

// One estimator sample: R_c now, outputs at the hit, then the discrete update (s^(0) <- s^(1)).
double sample(tests::BlockHarness& h, const Vector3d& R_c) {
  h.set("R_c", Eigen::MatrixXd(R_c));
  h.set_sample_hit(true);
  const double s = h.eval_scalar("s_hat");
  h.update_discrete();
  return s;
}

const Vector3d kA6Point(0.50, 0.10, 0.30);  // SPEC A.6: robot at rest off the c = 1 helix

}  // namespace

// =============================================================================================
// ArcLengthEstimator, eq. (6.1) = S-61

TEST_CASE("ArcLengthEstimator: ports, feedthrough from R_c, discrete state and registry defaults") {
  auto est = tests::make_block("ArcLengthEstimator", {{"path", "helix"}});
  tests::BlockHarness h(*est);
  CHECK(h.input_names() == Strings{"R_c"});
  CHECK(h.output_names() == Strings{"s_hat", "R_ref", "T_ref", "kN_ref"});
  for (const std::string out : {"s_hat", "R_ref", "T_ref", "kN_ref"}) {
    CAPTURE(out);
    CHECK(h.feeds_through("R_c", out));  // outputs at a hit are computed from R_c now
  }
  // Defaults (register_feedback.cpp docs): period 1 ms, offset 0, s0 = 0, init_iterations = 0.
  REQUIRE(est->sample_time().is_discrete());
  CHECK(est->sample_time().period == 0.001);
  CHECK(est->sample_time().offset == 0.0);
  CHECK_NEAR(h.discrete_states(), Vector2d(0.0, 0.0), tests::kExact);  // [s^(0), primed]
  // init_iterations = 0: the first sample is one S-61 step from s0 = 0 (SPEC A.6 first iterate).
  CHECK_NEAR(sample(h, kA6Point), 0.314222, kPrinted6);
  CHECK(h.discrete_states()[1] == 1.0);  // primed after the first hit

  auto shifted = tests::make_block("ArcLengthEstimator",
                      {{"path", "helix"}, {"period", "0.01"}, {"offset", "0.005"}, {"s0", "0.3"}});
  CHECK(shifted->sample_time().period == 0.01);
  CHECK(shifted->sample_time().offset == 0.005);
  CHECK_NEAR(tests::BlockHarness(*shifted).discrete_states(), Vector2d(0.3, 0.0), tests::kExact);
}

TEST_CASE("ArcLengthEstimator: rejected parameters and their messages") {
  const std::string T = "ArcLengthEstimator";
  rejects(T, {}, "missing required attribute 'path'");
  rejects(T, {{"path", "circle"}}, "attribute 'path': expected 'line', 'helix' or 'user'");
  rejects(T, {{"path", "helix"}, {"period", "0"}},
          "attribute 'period': expected a sample time > 0 s, got 0");
  rejects(T, {{"path", "helix"}, {"period", "-0.001"}},
          "attribute 'period': expected a sample time > 0 s, got -0.001");
  rejects(T, {{"path", "helix"}, {"offset", "0.001"}},
          "attribute 'offset': expected 0 <= offset < period, got 0.001");
  rejects(T, {{"path", "helix"}, {"offset", "-0.0005"}},
          "attribute 'offset': expected 0 <= offset < period, got -0.0005");
  rejects(T, {{"path", "helix"}, {"init_iterations", "-1"}},
          "attribute 'init_iterations': expected 0..100000, got -1");
  rejects(T, {{"path", "helix"}, {"init_iterations", "2.5"}}, "must be an integer");
  rejects(T, {{"path", "helix"}, {"a", "0"}, {"c", "0"}}, "a helix needs a > 0 or c != 0");
  rejects(T, {{"path", "helix"}, {"G1", "50"}}, "unknown attribute 'G1'");
}

TEST_CASE(
    "ArcLengthEstimator on a line: s_hat is the projection onto the line after exactly one step") {
  // S-57 with heading h: R(s) = [x0 + s cos h, y0 + s sin h, l_u theta0], T = [cos h, sin h, 0]
  // (constant). S-61 from any s^(0): s^(1) = s^(0) + (R_c - R(s^(0))) . T
  //   = (R_c - [x0, y0, l_u theta0]) . T, the foot of the perpendicular, whatever s^(0).
  struct Line {
    Raw raw;
    double x0, y0, h, theta0;
  };
  const Line lines[] = {
      {{{"path", "line"}}, 0.464, 0.0, kPi / 2, 0.0},  // the defaults: S-57
      {{{"path", "line"},
        {"x0", "0.1"},
        {"y0", "-0.2"},
        {"heading", "0.3"},
        {"theta0", "0.5"},
        {"s0", "2.5"}},
       0.1,
       -0.2,
       0.3,
       0.5},
  };
  std::mt19937 rng(6061);  // fixed seed
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Line& line : lines) {
    auto est = tests::make_block("ArcLengthEstimator", line.raw);
    tests::BlockHarness h(*est);
    const Vector3d T(std::cos(line.h), std::sin(line.h), 0.0);
    const Vector3d start(line.x0, line.y0, line.theta0);
    for (int j = 0; j < 20; ++j) {
      const Vector3d R_c(u(rng), u(rng), u(rng));  // anywhere, on or off the line
      const double foot = (R_c - start).dot(T);
      CAPTURE(j);
      const double s1 = sample(h, R_c);
      CHECK_NEAR(s1, foot, tests::kRoundoff);
      // The reference at s_hat: R(foot), and R_c - R(s_hat) is perpendicular to T.
      CHECK_NEAR(h.eval("R_ref"), Vector3d(start + foot * T), tests::kRoundoff);
      CHECK_NEAR(h.eval("T_ref"), T, tests::kRoundoff);
      CHECK_NEAR(h.eval("kN_ref"), Vector3d::Zero(), tests::kExact);
      CHECK_NEAR((R_c - h.eval("R_ref")).dot(T), 0.0, tests::kRoundoff);
      // At rest it stays there: the next sample with the same R_c returns the same value.
      CHECK_NEAR(sample(h, R_c), s1, tests::kRoundoff);
    }
  }
}

TEST_CASE("ArcLengthEstimator on the helix c = 1: SPEC A.6 iterates and the Newton nearest point") {
  auto est = tests::make_block("ArcLengthEstimator", {{"path", "helix"}, {"a", "0.464"}, {"c", "1"}});
  tests::BlockHarness h(*est);
  // SPEC A.6: from s0 = 0 the iterates are 0.314222, 0.309014, 0.309102 -> 0.309100.
  CHECK_NEAR(sample(h, kA6Point), 0.314222, kPrinted6);
  CHECK_NEAR(sample(h, kA6Point), 0.309014, kPrinted6);
  CHECK_NEAR(sample(h, kA6Point), 0.309102, kPrinted6);
  double s = 0.0;
  for (int k = 0; k < 40; ++k) s = sample(h, kA6Point);
  const double s_newton = nearest_helix_point(kA6Point, 1.0, 0.3);
  CHECK_NEAR(s_newton, 0.309100, kPrinted6);  // the Newton point is A.6's limit
  // The fixed point of S-61 is the nearest point (the stationary point of the distance).
  CHECK_NEAR(s, s_newton, tests::kRoundoff);
  const HelixPoint ref = helix(s_newton, 1.0);
  CHECK_NEAR(h.eval("R_ref"), ref.R, tests::kRoundoff);
  CHECK_NEAR(h.eval("T_ref"), ref.T, tests::kRoundoff);
  CHECK_NEAR(h.eval("kN_ref"), ref.kN, tests::kRoundoff);
}

TEST_CASE("ArcLengthEstimator at rest: no drift, on and off the path (SPEC 2.12, A.6)") {
  // After convergence the projection is zero to roundoff, so s_hat stays where it is: checked
  // over 2000 further samples (2 s at 1 ms) for a point on the c = 1 helix (s = 0.7 m) and
  // for SPEC A.6's point off it. A drift of even 1e-15 per sample would show as 2e-12.
  const double s_on = 0.7;
  const Vector3d points[] = {helix(s_on, 1.0).R, kA6Point};
  const double expected[] = {s_on, nearest_helix_point(kA6Point, 1.0, 0.3)};
  for (int j = 0; j < 2; ++j) {
    CAPTURE(j);
    auto est = tests::make_block("ArcLengthEstimator", {{"path", "helix"}});
    tests::BlockHarness h(*est);
    double s = 0.0;
    for (int k = 0; k < 50; ++k) s = sample(h, points[j]);  // converge (contraction < 0.2)
    CHECK_NEAR(s, expected[j], tests::kRoundoff);
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) worst = std::max(worst, std::abs(sample(h, points[j]) - s));
    INFO("largest change of s_hat over 2000 samples at rest: " << worst << " m");
    CHECK(worst <= tests::kRoundoff.abs);
  }
}

TEST_CASE(
    "ArcLengthEstimator init_iterations: the first sample starts at the fixed point (Appendix B)") {
  const double s_star = nearest_helix_point(kA6Point, 1.0, 0.3);
  auto est = tests::make_block("ArcLengthEstimator", {{"path", "helix"}, {"init_iterations", "50"}});
  tests::BlockHarness h(*est);
  CHECK_NEAR(sample(h, kA6Point), s_star, tests::kRoundoff);  // 51 steps at the first sample
  // Only the first sample iterates: the next one is a single S-61 step from s_star.
  const Vector3d moved = kA6Point + Vector3d(0.0, 0.01, 0.0);
  const HelixPoint at = helix(s_star, 1.0);
  CHECK_NEAR(sample(h, moved), s_star + (moved - at.R).dot(at.T), tests::kRoundoff);

  // init_iterations = 2: the first sample applies S-61 three times (A.6's third iterate).
  auto three = tests::make_block("ArcLengthEstimator", {{"path", "helix"}, {"init_iterations", "2"}});
  tests::BlockHarness h3(*three);
  CHECK_NEAR(sample(h3, kA6Point), 0.309102, kPrinted6);
}

TEST_CASE("ArcLengthEstimator with a user path equal to the helix equals path=helix") {
  engine::ExpressionScope scope;  // diagram parameters, bound as constants in the expressions
  scope.set("a", 0.464);
  scope.set("c", 1.0);
  scope.set("k", std::hypot(0.464, 1.0));
  auto user = tests::make_block("ArcLengthEstimator",
                   {{"path", "user"},
                    {"R", "a*cos(s/k), a*sin(s/k), c*s/k"},
                    {"T", "-(a/k)*sin(s/k), (a/k)*cos(s/k), c/k"},
                    {"kN", "-(a/k^2)*cos(s/k), -(a/k^2)*sin(s/k), 0"},
                    {"init_iterations", "5"}},
                   scope);
  auto hel = tests::make_block("ArcLengthEstimator", {{"path", "helix"}, {"init_iterations", "5"}});
  tests::BlockHarness hu(*user), hh(*hel);
  // A robot off the path by a decaying error while the path point moves (the E-6.1 setting).
  for (int k = 0; k < 200; ++k) {
    const double t = 0.001 * k;
    const Vector3d R_c = helix(0.5 * t, 1.0).R + std::exp(-t) * Vector3d(0.05, -0.05, 0.10);
    CAPTURE(k);
    CHECK_NEAR(sample(hu, R_c), sample(hh, R_c), tests::kRoundoff);
    for (const std::string out : {"R_ref", "T_ref", "kN_ref"}) {
      CAPTURE(out);
      CHECK_NEAR(hu.eval(out), hh.eval(out), tests::kRoundoff);
    }
  }
}

// =============================================================================================
// WorkspaceFeedback, eq. (6.2) = S-62

TEST_CASE(
    "WorkspaceFeedback: ports, feedthrough, and the registry defaults L = 1, tangent_sign none") {
  auto b = tests::make_block("WorkspaceFeedback", {{"G1", "50"}, {"G2", "20"}});
  tests::BlockHarness h(*b);
  CHECK(h.input_names() == Strings{"R_ref", "T_ref", "R_c", "T_c", "U"});
  CHECK(h.output_names() == Strings{"dkN"});
  for (const std::string in : {"R_ref", "T_ref", "R_c", "T_c", "U"}) {
    CAPTURE(in);
    CHECK(h.feeds_through(in, "dkN"));
  }
  // Scalar gains broadcast; L = 1:  dkN = 50 (R_ref - R_c) + 20 (T_ref - T_c).
  //   dR = (0.464 - 0.4536, 0.2 - 0.2, 0 - 0.0339) = (0.0104, 0, -0.0339)
  //   dT = (0, 1, 0) - (0.1, 0.99, 0.05) = (-0.1, 0.01, -0.05)
  //   dkN = (0.52 - 2.0, 0 + 0.2, -1.695 - 1.0) = (-1.48, 0.2, -2.695)
  h.set("R_ref", {0.464, 0.2, 0.0}).set("R_c", {0.4536, 0.2, 0.0339});
  h.set("T_ref", {0.0, 1.0, 0.0}).set("T_c", {0.1, 0.99, 0.05}).set("U", -0.1);
  // tangent_sign none (default): U is not read, even when negative.
  CHECK_NEAR(h.eval("dkN"), Vector3d(-1.48, 0.2, -2.695), tests::kRoundoff);
}

TEST_CASE("WorkspaceFeedback (6.2): hand-worked dkN, errors are reference minus actual") {
  auto b = tests::make_block("WorkspaceFeedback", {{"G1", "[50 40 30]"}, {"G2", "[20 10 5]"}, {"L", "2"}});
  tests::BlockHarness h(*b);
  // dR = R_ref - R_c = (0.464 - 0.45, 0.3 - 0.31, 0.1 - 0.12) = (0.014, -0.01, -0.02)
  // dT = T_ref - T_c = (0 - 0.1, 1 - 0.99, 0 - 0)             = (-0.1, 0.01, 0)
  // dkN = G1 dR / L^2 + G2 dT / L
  //     = (50*0.014/4 + 20*(-0.1)/2, 40*(-0.01)/4 + 10*0.01/2, 30*(-0.02)/4 + 0)
  //     = (0.175 - 1, -0.1 + 0.05, -0.15) = (-0.825, -0.05, -0.15)
  h.set("R_ref", {0.464, 0.3, 0.1}).set("R_c", {0.45, 0.31, 0.12});
  h.set("T_ref", {0.0, 1.0, 0.0}).set("T_c", {0.1, 0.99, 0.0}).set("U", 0.1);
  CHECK_NEAR(h.eval("dkN"), Vector3d(-0.825, -0.05, -0.15), tests::kRoundoff);
  // Sign: a robot left of the line (X_c < X_ref) with no tangent error is bent toward +X.
  h.set("T_c", {0.0, 1.0, 0.0}).set("R_c", {0.45, 0.3, 0.1});
  const VectorXd d = h.eval("dkN");
  CHECK(d[0] > 0.0);
  CHECK_NEAR(d, Vector3d(50 * 0.014 / 4, 0, 0), tests::kRoundoff);
}

TEST_CASE("WorkspaceFeedback tangent_sign=U flips the tangent term for U < 0 only (SPEC C.6)") {
  auto b = tests::make_block("WorkspaceFeedback",
                {{"G1", "[50 40 30]"}, {"G2", "[20 10 5]"}, {"L", "2"}, {"tangent_sign", "U"}});
  tests::BlockHarness h(*b);
  h.set("R_ref", {0.464, 0.3, 0.1}).set("R_c", {0.45, 0.31, 0.12});
  h.set("T_ref", {0.0, 1.0, 0.0}).set("T_c", {0.1, 0.99, 0.0});
  // Position part (0.175, -0.1, -0.15), tangent part (-1, 0.05, 0) (previous test).
  h.set("U", 0.1);
  CHECK_NEAR(h.eval("dkN"), Vector3d(-0.825, -0.05, -0.15), tests::kRoundoff);
  h.set("U", 0.0);  // sign(0) taken as +1: only U < 0 flips
  CHECK_NEAR(h.eval("dkN"), Vector3d(-0.825, -0.05, -0.15), tests::kRoundoff);
  h.set("U", -0.1);  // (0.175 + 1, -0.1 - 0.05, -0.15)
  CHECK_NEAR(h.eval("dkN"), Vector3d(1.175, -0.15, -0.15), tests::kRoundoff);
}

TEST_CASE("WorkspaceFeedback: rejected parameters and their messages") {
  const std::string T = "WorkspaceFeedback";
  rejects(T, {{"G2", "20"}}, "missing required attribute 'G1'");
  rejects(T, {{"G1", "50"}}, "missing required attribute 'G2'");
  rejects(T, {{"G1", "[50 50]"}, {"G2", "20"}},
          "attribute 'G1': expected a scalar or 3 gains (X, Y, l_u theta), got 2 values");
  rejects(T, {{"G1", "50"}, {"G2", "[1 2 3 4]"}},
          "attribute 'G2': expected a scalar or 3 gains (X, Y, l_u theta), got 4 values");
  rejects(T, {{"G1", "50"}, {"G2", "20"}, {"L", "0"}}, "attribute 'L': expected > 0 m, got 0");
  rejects(T, {{"G1", "50"}, {"G2", "20"}, {"tangent_sign", "sign"}},
          "attribute 'tangent_sign': expected 'none' or 'U', got 'sign'");
  rejects(T, {{"G1", "50"}, {"G2", "20"}, {"G3", "10"}}, "unknown attribute 'G3'");
}

// =============================================================================================
// ResizeFeedback, eq. (6.5) = S-65, optional damping

TEST_CASE("ResizeFeedback (6.5): printed law, ports without G4, hand-worked output") {
  auto b = tests::make_block("ResizeFeedback", {{"G3", "10"}, {"L", "2"}});
  tests::BlockHarness h(*b);
  CHECK(h.input_names() == Strings{"E_ref", "E_c"});  // no damping inputs
  CHECK(h.output_names() == Strings{"ddE_fb"});
  CHECK(h.feeds_through("E_ref", "ddE_fb"));
  CHECK(h.feeds_through("E_c", "ddE_fb"));
  // ddE = G3/L^2 (E_ref - E_c) = 10/4 (0.2 - 0.226, 0.5 - 0.4) = 2.5 (-0.026, 0.1)
  //     = (-0.065, 0.25); E-7.3L start: the size is too large, so l'' is commanded negative.
  h.set("E_ref", {0.2, 0.5}).set("E_c", {0.226, 0.4});
  CHECK_NEAR(h.eval("ddE_fb"), Vector2d(-0.065, 0.25), tests::kRoundoff);
  // Default L = 1.
  auto d = tests::make_block("ResizeFeedback", {{"G3", "10"}});
  tests::BlockHarness hd(*d);
  hd.set("E_ref", {0.2, 0.5}).set("E_c", {0.226, 0.4});
  CHECK_NEAR(hd.eval("ddE_fb"), Vector2d(-0.26, 1.0), tests::kRoundoff);
}

TEST_CASE("ResizeFeedback with G4: damping term G4/L (dE_ref - dE_c) and its inputs") {
  auto b = tests::make_block("ResizeFeedback", {{"G3", "10"}, {"L", "2"}, {"G4", "6"}});
  tests::BlockHarness h(*b);
  CHECK(h.input_names() == Strings{"E_ref", "E_c", "dE_ref", "dE_c"});
  for (const std::string in : {"E_ref", "E_c", "dE_ref", "dE_c"}) {
    CAPTURE(in);
    CHECK(h.feeds_through(in, "ddE_fb"));
  }
  // position part (-0.065, 0.25) as above; damping part 6/2 ((0.01, 0) - (0.05, 0.02))
  //   = 3 (-0.04, -0.02) = (-0.12, -0.06); total (-0.185, 0.19).
  h.set("E_ref", {0.2, 0.5}).set("E_c", {0.226, 0.4});
  h.set("dE_ref", {0.01, 0.0}).set("dE_c", {0.05, 0.02});
  CHECK_NEAR(h.eval("ddE_fb"), Vector2d(-0.185, 0.19), tests::kRoundoff);
  // G4 = 0 (what fig_6_5_feedback.xml passes for the printed law) gives the printed output.
  auto z = tests::make_block("ResizeFeedback", {{"G3", "10"}, {"L", "2"}, {"G4", "0"}});
  tests::BlockHarness hz(*z);
  hz.set("E_ref", {0.2, 0.5}).set("E_c", {0.226, 0.4});
  hz.set("dE_ref", {0.01, 0.0}).set("dE_c", {0.05, 0.02});
  CHECK_NEAR(hz.eval("ddE_fb"), Vector2d(-0.065, 0.25), tests::kRoundoff);
}

TEST_CASE("ResizeFeedback: rejected parameters and their messages") {
  const std::string T = "ResizeFeedback";
  rejects(T, {}, "missing required attribute 'G3'");
  rejects(T, {{"G3", "10"}, {"L", "-1"}}, "attribute 'L': expected > 0 m, got -1");
  rejects(T, {{"G3", "10"}, {"G1", "50"}}, "unknown attribute 'G1'");
}

// =============================================================================================
// MeasuredMotion and MeasuredResize (Fig. 6.5 RobotFeedback / SizeFeedback)

TEST_CASE("MeasuredMotion: T_c = R_dot/|R_dot|, U = T_ref . R_dot, T_c = T_ref at rest") {
  auto b = tests::make_block("MeasuredMotion", {});
  tests::BlockHarness h(*b);
  CHECK(h.input_names() == Strings{"R_dot", "T_ref"});
  CHECK(h.output_names() == Strings{"T_c", "U"});
  for (const std::string in : {"R_dot", "T_ref"})
    for (const std::string out : {"T_c", "U"}) {
      CAPTURE(in);
      CAPTURE(out);
      CHECK(h.feeds_through(in, out));
    }
  // |(0.03, 0.04, 0)| = 0.05: T_c = (0.6, 0.8, 0); U = (0, 1, 0) . R_dot = 0.04.
  h.set("R_dot", {0.03, 0.04, 0.0}).set("T_ref", {0.0, 1.0, 0.0});
  CHECK_NEAR(h.eval("T_c"), Vector3d(0.6, 0.8, 0.0), tests::kRoundoff);
  CHECK_NEAR(h.eval_scalar("U"), 0.04, tests::kRoundoff);
  // Pulled back: T_c follows the motion (-T), U is negative (SPEC C.6, Appendix B).
  h.set("R_dot", {0.0, -0.1, 0.0});
  CHECK_NEAR(h.eval("T_c"), Vector3d(0.0, -1.0, 0.0), tests::kRoundoff);
  CHECK_NEAR(h.eval_scalar("U"), -0.1, tests::kRoundoff);
  // At rest: no tangent error (T_c = T_ref, whatever T_ref is), U = 0.
  h.set("R_dot", {0.0, 0.0, 0.0}).set("T_ref", {0.6, 0.0, 0.8});
  CHECK_NEAR(h.eval("T_c"), Vector3d(0.6, 0.0, 0.8), tests::kExact);
  CHECK_NEAR(h.eval_scalar("U"), 0.0, tests::kExact);
  // Default min_speed 1e-9 m/s: 5e-10 counts as rest, 2e-9 as motion.
  h.set("R_dot", {5e-10, 0.0, 0.0});
  CHECK_NEAR(h.eval("T_c"), Vector3d(0.6, 0.0, 0.8), tests::kExact);
  h.set("R_dot", {2e-9, 0.0, 0.0});
  CHECK_NEAR(h.eval("T_c"), Vector3d(1.0, 0.0, 0.0), tests::kRoundoff);

  auto slow = tests::make_block("MeasuredMotion", {{"min_speed", "1e-3"}});
  tests::BlockHarness hs(*slow);
  hs.set("R_dot", {5e-4, 0.0, 0.0}).set("T_ref", {0.0, 1.0, 0.0});
  CHECK_NEAR(hs.eval("T_c"), Vector3d(0.0, 1.0, 0.0), tests::kExact);
  rejects("MeasuredMotion", {{"min_speed", "0"}}, "attribute 'min_speed': expected > 0 m/s, got 0");
}

TEST_CASE("MeasuredResize: E_c = [l_c, alpha], dE_c = [l_dot/U, 0], 0 at rest") {
  auto b = tests::make_block("MeasuredResize", {{"alpha", "-pi/6"}});
  tests::BlockHarness h(*b);
  CHECK(h.input_names() == Strings{"l_c", "l_dot", "U"});
  CHECK(h.output_names() == Strings{"E_c", "dE_c"});
  CHECK(h.feeds_through("l_c", "E_c"));
  CHECK_FALSE(h.feeds_through("l_dot", "E_c"));
  CHECK_FALSE(h.feeds_through("U", "E_c"));
  CHECK_FALSE(h.feeds_through("l_c", "dE_c"));
  CHECK(h.feeds_through("l_dot", "dE_c"));
  CHECK(h.feeds_through("U", "dE_c"));
  // dl/ds = l_dot / U = -0.002 / 0.1 = -0.02.
  h.set("l_c", 0.226).set("l_dot", -0.002).set("U", 0.1);
  CHECK_NEAR(h.eval("E_c"), Vector2d(0.226, -kPi / 6), tests::kRoundoff);
  CHECK_NEAR(h.eval("dE_c"), Vector2d(-0.02, 0.0), tests::kRoundoff);
  h.set("U", -0.1);  // pulled back: the same time rate is +0.02 per metre of s
  CHECK_NEAR(h.eval("dE_c"), Vector2d(0.02, 0.0), tests::kRoundoff);
  h.set("U", 0.0);  // at rest
  CHECK_NEAR(h.eval("dE_c"), Vector2d(0.0, 0.0), tests::kExact);
  h.set("U", 5e-10);  // below the default min_speed 1e-9
  CHECK_NEAR(h.eval("dE_c"), Vector2d(0.0, 0.0), tests::kExact);

  rejects("MeasuredResize", {}, "missing required attribute 'alpha'");
  rejects("MeasuredResize", {{"alpha", "0"}, {"min_speed", "-1"}},
          "attribute 'min_speed': expected > 0 m/s, got -1");
}

TEST_CASE("cobot feedback: the five types are documented in category cobot") {
  for (const std::string type : {"ArcLengthEstimator", "WorkspaceFeedback", "ResizeFeedback",
                                 "MeasuredMotion", "MeasuredResize"}) {
    CAPTURE(type);
    const engine::Registry::Entry* e = tests::registry().find(type);
    REQUIRE(e != nullptr);
    CHECK(e->doc.category == "cobot");
    CHECK_FALSE(e->doc.reference.empty());
    CHECK_FALSE(e->doc.equation.empty());
  }
}

TEST_CASE("cobot: an unknown attribute's message lists every attribute, the absent optional ones too") {
  // The expressions of a user path and ResizeFeedback's G4 are optional without a default
  // value; the "known" list still names them (the datasheet's parameter list, in its order).
  rejects("WorkspaceReference", {{"path", "line"}, {"hedding", "1"}},
          "unknown attribute 'hedding' (known: path, x0, y0, heading, theta0, a, c, R, T, kN, "
          "l_u, check_range); did you mean 'heading'?");
  rejects("ArcLengthEstimator", {{"path", "helix"}, {"G1", "50"}},
          "unknown attribute 'G1' (known: period, offset, s0, init_iterations, path, x0, y0, "
          "heading, theta0, a, c, R, T, kN, l_u, check_range)");
  rejects("ResizeFeedback", {{"G3", "10"}, {"G5", "1"}}, "unknown attribute 'G5' (known: G3, L, G4)");
}

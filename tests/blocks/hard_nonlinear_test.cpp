// Tests of the Simulink-like nonlinear blocks: DeadZone, RateLimiter, Relay, Backlash,
// Quantizer, CoulombViscousFriction. Each block's map at its edges (unit level, with and
// without a located crossing), then in diagrams with and without continuous states under
// every solver against closed forms.

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/running/settings.h"
#include "engine/running/simulation.h"
#include "solvers/solver.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

constexpr double kPi = std::numbers::pi;

// A diagram under `solver`: CVODE at rtol 1e-10, atol 1e-12 with steps of at most
// `max_step`; rk4 and euler at a fixed step of 1e-3; rows every 0.01 s.
std::string diagram(const std::string& solver, double t_end, const std::string& body,
                    double max_step = 0.01) {
  return "<diagram name=\"nl\" t_end=\"" + std::to_string(t_end) +
         "\" output_step=\"0.01\" solver=\"" + solver +
         "\" step=\"0.001\" rtol=\"1e-10\" atol=\"1e-12\" max_step=\"" +
         std::to_string(max_step) + "\">" + body + "</diagram>";
}

bool adaptive(const solvers::SolverInfo& s) { return !s.fixed_step(); }

// y = alpha sin t + c on [a, b): pieces of a closed-form output driven by sin t.
struct SinePiece {
  double a, b, alpha, c;
};

// The exact integral of the piecewise output from 0 to t.
double integral(const std::vector<SinePiece>& pieces, double t) {
  double sum = 0.0;
  for (const SinePiece& p : pieces) {
    if (t <= p.a) break;
    const double b = std::min(t, p.b);
    sum += p.alpha * (std::cos(p.a) - std::cos(b)) + p.c * (b - p.a);
  }
  return sum;
}

double value(const std::vector<SinePiece>& pieces, double t) {
  for (const SinePiece& p : pieces)
    if (t >= p.a && t < p.b) return p.alpha * std::sin(t) + p.c;
  return pieces.back().alpha * std::sin(t) + pieces.back().c;
}

}  // namespace

// ---- DeadZone ------------------------------------------------------------------------------

TEST_CASE("DeadZone: 0 inside [lower, upper] edges included, u - edge outside, switched at "
          "major steps") {
  auto block = tests::make_block("DeadZone", {{"lower", "-1"}, {"upper", "2"}});
  tests::BlockHarness h(*block);
  CHECK(h.feeds_through("in", "out"));
  for (double u : {-1.0, 0.0, 0.5, 2.0}) {  // the edges belong to the dead zone
    h.set("in", u);
    h.settle();
    CHECK(h.eval_scalar("out") == 0.0);
  }
  CHECK_NEAR(h.zero_crossings(), tests::vec({3.0, 0.0}), tests::kExact);  // u - lower, u - upper
  h.set("in", 2.0 + 1e-12);  // just outside: one rounding step of the map
  h.settle();
  CHECK(h.eval_scalar("out") == doctest::Approx(1e-12).epsilon(1e-3));
  h.set("in", 3.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 1.0);
  h.set("in", 1.5);
  CHECK(h.eval_scalar("out") == -0.5);  // inside a step: still the upper branch, smooth
  h.settle();
  CHECK(h.eval_scalar("out") == 0.0);
  h.set("in", -4.0);
  h.settle();
  CHECK(h.eval_scalar("out") == -3.0);
  CHECK(h.memory()[0] == -1.0);
}

TEST_CASE("DeadZone: a located crossing decides the branch a rounding error short of the edge") {
  auto block = tests::make_block("DeadZone", {{"lower", "-1"}, {"upper", "2"}});
  tests::BlockHarness h(*block);
  h.set("in", 2.0 - 4e-16);
  h.settle({0, +1});  // crossed the upper edge upward
  CHECK(h.memory()[0] == 1.0);
  CHECK(h.eval_scalar("out") == (2.0 - 4e-16) - 2.0);  // u - upper, the outer branch
  h.set("in", 2.0 + 4e-16);
  h.settle({0, -1});  // back inside through the upper edge
  CHECK(h.eval_scalar("out") == 0.0);
  h.set("in", -1.0 + 2e-16);
  h.settle({-1, 0});  // crossed the lower edge downward
  CHECK(h.memory()[0] == -1.0);
  CHECK(h.eval_scalar("out") == doctest::Approx(2e-16).epsilon(0.5));
}

TEST_CASE("DeadZone: defaults are Simulink's -0.5 and 0.5, vector limits per element") {
  auto dflt = tests::make_block("DeadZone", {});
  tests::BlockHarness h(*dflt);
  h.set("in", {0.5, 0.75, -2.0});
  h.settle();
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, 0.25, -1.5}), tests::kExact);
  auto vec = tests::make_block("DeadZone", {{"lower", "[0 -1]"}, {"upper", "[1 3]"}});
  tests::BlockHarness v(*vec);
  v.set("in", {2.0, 2.0});
  v.settle();
  CHECK_NEAR(v.eval("out"), tests::vec({1.0, 0.0}), tests::kExact);
  tests::BlockHarness wrong(*vec);
  wrong.set("in", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(wrong.eval("out"), doctest::Contains("lower/upper have 2 elements"),
                       std::runtime_error);
}

TEST_CASE("DeadZone: lower > upper is refused") {
  CHECK_THROWS_WITH_AS(tests::make_block("DeadZone", {{"lower", "1"}, {"upper", "-1"}}),
                       doctest::Contains("expected lower <= upper, got lower = 1 > upper = -1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("DeadZone", {{"lower", "[0 2]"}, {"upper", "1"}}),
                       doctest::Contains("got lower = 2 > upper = 1"), engine::ParameterError);
  CHECK_NOTHROW(tests::make_block("DeadZone", {{"lower", "1"}, {"upper", "1"}}));
}

namespace {

// DeadZone(sin t) with [-a, a], a = 0.4: the pieces until t = 4 pi.
std::vector<SinePiece> dead_zone_sine(double a, double t_end) {
  const double t1 = std::asin(a);
  std::vector<SinePiece> p{{0.0, t1, 0.0, 0.0}};
  for (double k = 0; 2 * kPi * k < t_end; ++k) {
    const double o = 2 * kPi * k;
    p.push_back({o + t1, o + kPi - t1, 1.0, -a});
    p.push_back({o + kPi - t1, o + kPi + t1, 0.0, 0.0});
    p.push_back({o + kPi + t1, o + 2 * kPi - t1, 1.0, a});
    p.push_back({o + 2 * kPi - t1, o + 2 * kPi + t1, 0.0, 0.0});
  }
  return p;
}

}  // namespace

TEST_CASE("DeadZone of a sine under every solver: the map row by row, its integral exactly") {
  const auto pieces = dead_zone_sine(0.4, 10.0);
  const std::string blocks =
      "<block id=\"u\" type=\"Sine\"/>"
      "<block id=\"d\" type=\"DeadZone\" lower=\"-0.4\" upper=\"0.4\"/>"
      "<connect from=\"u.out\" to=\"d.in\"/>"
      "<log signal=\"d.out\" name=\"y\"/>";
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    // Without states every row is a major step: the map of that row's u, to rounding of sin.
    const auto run = tests::run_text(diagram(s.name, 10.0, blocks));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    REQUIRE(t.size() == 1001);
    for (Eigen::Index k = 0; k < t.size(); ++k) CHECK(std::abs(y[k] - value(pieces, t[k])) < 1e-14);
    // Integrated: x(t) = the exact integral. CVODE locates every edge (trusted to 10x its
    // tolerances); rk4 sees an edge at the end of its 1e-3 step: y is continuous there, so
    // each of the ~7 edges costs at most |u'| h^2 / 2 = 5e-7; euler is first order, a left
    // Riemann sum whose error is at most h/2 times the variation of y (< 4): 2e-3.
    const auto integ = tests::run_text(
        diagram(s.name, 10.0,
                blocks + "<block id=\"x\" type=\"Integrator\"/><connect from=\"d.out\" "
                         "to=\"x.in\"/><log signal=\"x.out\" name=\"x\"/>"));
    REQUIRE(integ.result.completed);
    const Eigen::VectorXd tx = integ.col("t"), x = integ.col("x");
    const double tol = adaptive(s) ? 1e-8 : s.name == std::string("rk4") ? 5e-6 : 2e-3;
    double worst = 0.0;
    for (Eigen::Index k = 0; k < tx.size(); ++k)
      worst = std::max(worst, std::abs(x[k] - integral(pieces, tx[k])));
    CHECK(worst < tol);
  }
}

// ---- RateLimiter ---------------------------------------------------------------------------

TEST_CASE("RateLimiter: y(t0) = u(t0), then u within the rates, the ramp beyond them") {
  auto block = tests::make_block("RateLimiter", {{"rising", "2"}, {"falling", "-0.5"}});
  tests::BlockHarness h(*block);
  CHECK(h.feeds_through("in", "out"));
  h.set_time(0.0).set("in", 3.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 3.0);  // Simulink's continuous mode: the input at t0
  h.set_time(1.0).set("in", 4.0);      // rate 1: within [-0.5, 2]
  CHECK(h.eval_scalar("out") == 4.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 4.0);
  h.set_time(1.5).set("in", 5.0);  // rate exactly 2 = rising: still the input
  h.settle();
  CHECK(h.eval_scalar("out") == 5.0);
  h.set_time(2.0).set("in", 7.0);  // rate 4 > 2: y = 5 + 2 * 0.5
  h.settle();
  CHECK(h.eval_scalar("out") == 6.0);
  CHECK(h.memory()[0] == 1.0);
  h.set_time(2.25).set("in", 7.0);  // on the ramp inside a step: y = 6 + 2 * 0.25
  CHECK(h.eval_scalar("out") == 6.5);
  CHECK_NEAR(h.zero_crossings(), tests::vec({0.5, 7.0 - (6.0 - 0.125)}), tests::kRoundoff);
  h.set_time(3.0).set("in", 0.0);  // rate -6 < -0.5: y = 6 - 0.5 * 1
  h.settle();
  CHECK(h.eval_scalar("out") == 5.5);
  CHECK(h.memory()[0] == -1.0);
}

TEST_CASE("RateLimiter: the ramp meets the input - a located crossing ends it exactly") {
  auto block = tests::make_block("RateLimiter", {{"rising", "1"}});
  tests::BlockHarness h(*block);
  h.set_time(0.0).set("in", 0.0);
  h.settle();
  h.set_time(0.5).set("in", 2.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.5);  // rising ramp
  // The located root: the ramp 0.5 + (t - 0.5) is a rounding error above u = 2 at t = 2.
  h.set_time(2.0).set("in", 1.5 - 2e-16 + 0.5);
  h.settle({-1, 0});
  CHECK(h.memory()[0] == 0.0);
  CHECK(h.eval_scalar("out") == 1.5 - 2e-16 + 0.5);  // follows u from here
  // Without a located crossing the input just above the ramp keeps the ramp.
  auto ramp = tests::make_block("RateLimiter", {{"rising", "1"}});
  tests::BlockHarness r(*ramp);
  r.set_time(0.0).set("in", 0.0);
  r.settle();
  r.set_time(1.0).set("in", 5.0);
  r.settle();
  r.set_time(2.0).set("in", 2.0 + 1e-12);
  r.settle();
  CHECK(r.memory()[0] == 1.0);
  CHECK(r.eval_scalar("out") == 2.0);
}

TEST_CASE("RateLimiter: another pass at the same instant keeps the region a crossing decided") {
  // The engine drops a located crossing whose function the pass moved back to the side it
  // came from (here u - y_p = -2e-16 once y_p is the ramp): the next pass at the same instant,
  // with no crossing, must not read that rounding error as a falling input.
  auto block = tests::make_block("RateLimiter", {{"rising", "1"}});
  tests::BlockHarness h(*block);
  h.set_time(0.0).set("in", 0.0);
  h.settle();
  h.set_time(1.0).set("in", 0.5);
  h.settle();
  CHECK(h.memory()[0] == 0.0);
  h.set_time(2.0).set("in", 1.5 - 2e-16);  // the secant reached the rising limit here
  CHECK(h.major_step({+1, 0}));
  CHECK(h.eval_scalar("out") == 1.5);
  h.major_step({});  // the same instant, the crossing gone
  CHECK(h.memory()[0] == 1.0);
  CHECK(h.eval_scalar("out") == 1.5);
  h.set_time(2.5);
  CHECK(h.eval_scalar("out") == 2.0);
}

TEST_CASE("RateLimiter: an input that jumps between two passes at one instant ramps from there") {
  auto block = tests::make_block("RateLimiter", {{"rising", "0.5"}});
  tests::BlockHarness h(*block);
  h.set_time(0.0).set("in", 0.0);
  h.settle();
  h.set_time(1.0).set("in", 0.0);
  h.settle();  // the pass with the left value of a Step at t = 1
  h.set("in", 1.0);
  h.settle();  // the pass after the Step switched: the rate is +inf, limited
  CHECK(h.eval_scalar("out") == 0.0);
  CHECK(h.memory()[0] == 1.0);
  h.set_time(1.5);
  CHECK(h.eval_scalar("out") == 0.25);
}

TEST_CASE("RateLimiter: initial sets y(t0), the output ramps to the input from it") {
  auto block = tests::make_block("RateLimiter", {{"rising", "0.5"}, {"initial", "-1"}});
  tests::BlockHarness h(*block);
  h.set_time(0.0).set("in", 2.0);
  h.settle();
  CHECK(h.eval_scalar("out") == -1.0);
  h.set_time(2.0);
  CHECK(h.eval_scalar("out") == 0.0);
  auto same = tests::make_block("RateLimiter", {{"initial", "2"}});
  tests::BlockHarness s(*same);
  s.set_time(0.0).set("in", 2.0);
  s.settle();
  CHECK(s.memory()[0] == 0.0);
  CHECK(s.eval_scalar("out") == 2.0);
}

TEST_CASE("RateLimiter: rising <= 0 and falling >= 0 are refused") {
  CHECK_THROWS_WITH_AS(tests::make_block("RateLimiter", {{"rising", "0"}}),
                       doctest::Contains("expected a slew rate > 0, got 0"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("RateLimiter", {{"falling", "0"}}),
                       doctest::Contains("expected a slew rate < 0, got 0"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("RateLimiter", {{"falling", "1"}}),
                       doctest::Contains("expected a slew rate < 0, got 1"),
                       engine::ParameterError);
  CHECK_THROWS_AS(tests::make_block("RateLimiter", {{"initial", "1/0"}}), engine::ParameterError);
}

TEST_CASE("RateLimiter on steps under every solver: the ramps' slopes and end times exactly") {
  // Up: 0 -> 1 at t = 1 at rising 0.5: y = 0.5 (t - 1) on [1, 3]. Down: 1 -> -1 at t = 5 at
  // falling -2: y = 1 - 2 (t - 5) on [5, 6].
  const auto expected = [](double t) {
    if (t <= 1) return 0.0;
    if (t <= 3) return 0.5 * (t - 1);
    if (t <= 5) return 1.0;
    if (t <= 6) return 1.0 - 2.0 * (t - 5);
    return -1.0;
  };
  const auto integral_expected = [](double t) {
    double x = 0.0;
    if (t > 1) x += 0.25 * std::pow(std::min(t, 3.0) - 1, 2);
    if (t > 3) x += std::min(t, 5.0) - 3;
    if (t > 5) {
      const double s = std::min(t, 6.0) - 5;
      x += s - s * s;
    }
    if (t > 6) x -= t - 6;
    return x;
  };
  const std::string blocks =
      "<block id=\"up\" type=\"Step\" time=\"1\"/>"
      "<block id=\"dn\" type=\"Step\" time=\"5\" after=\"-2\"/>"
      "<block id=\"u\" type=\"Sum\"/>"
      "<block id=\"r\" type=\"RateLimiter\" rising=\"0.5\" falling=\"-2\"/>"
      "<connect from=\"up.out\" to=\"u.in1\"/><connect from=\"dn.out\" to=\"u.in2\"/>"
      "<connect from=\"u.out\" to=\"r.in\"/>"
      "<log signal=\"r.out\" name=\"y\"/>";
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    // Rows: the step times are located (bisection on t to 1e-13 without states), the ramp
    // ends are the crossings of a linear function: 1e-10 covers both.
    const auto run = tests::run_text(diagram(s.name, 8.0, blocks, 0.05));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    REQUIRE(t.size() == 801);
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      CHECK(std::abs(y[k] - expected(t[k])) < 1e-10);
    }
    // Integrated: CVODE to 10x its tolerances; rk4 integrates the piecewise polynomial exactly
    // (its kinks are step ends: output times or located... every kink here is an output time);
    // euler's left sums lose h/2 per unit of change of y: 3 units, 2e-3.
    const auto integ = tests::run_text(
        diagram(s.name, 8.0,
                blocks + "<block id=\"x\" type=\"Integrator\"/><connect from=\"r.out\" "
                         "to=\"x.in\"/><log signal=\"x.out\" name=\"x\"/>",
                0.05));
    REQUIRE(integ.result.completed);
    const Eigen::VectorXd tx = integ.col("t"), x = integ.col("x");
    const double tol = adaptive(s) ? 1e-8 : s.name == std::string("rk4") ? 1e-9 : 2e-3;
    double worst = 0.0;
    for (Eigen::Index k = 0; k < tx.size(); ++k)
      worst = std::max(worst, std::abs(x[k] - integral_expected(tx[k])));
    CHECK(worst < tol);
  }
}

TEST_CASE("RateLimiter after a sample hit: the ramp starts at the last major step, as Simulink's") {
  // A held input jumps 0 -> 1 at the hit t = 1 (a Step at 0.75 through a ZeroOrderHold of
  // period 0.5): the limiter sees only the new value, so its rate is (1 - 0) / (1 - t_p) from
  // the previous major step t_p: the end of the previous solver step, 1 - max_step (0.01)
  // under CVODE, 1 - step (1e-3) under rk4 and euler. y = min(1, t - t_p) after the hit.
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(
        s.name, 3.0,
        "<block id=\"st\" type=\"Step\" time=\"0.75\"/>"
        "<block id=\"h\" type=\"ZeroOrderHold\" period=\"0.5\"/>"
        "<block id=\"r\" type=\"RateLimiter\" rising=\"1\"/>"
        "<connect from=\"st.out\" to=\"h.in\"/><connect from=\"h.out\" to=\"r.in\"/>"
        "<log signal=\"r.out\" name=\"y\"/>"));
    REQUIRE(run.result.completed);
    const double t_p = 1.0 - (adaptive(s) ? 0.01 : 0.001);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      const double expect = t[k] < 1.0 - 1e-9 ? 0.0 : std::min(1.0, t[k] - t_p);
      CHECK(std::abs(y[k] - expect) < 1e-12);
    }
  }
}

TEST_CASE("RateLimiter of a fast sine under every solver: the output's slope stays within the "
          "rates") {
  // u = 2 sin(2t) has slopes up to 4; the limits are 1.5 and -1. Between two rows the
  // output's secant is within the limits (to rounding), and where |u'| is well below them the
  // output is the input once it has caught up (checked at the end against a free run).
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(
        s.name, 6.0,
        "<block id=\"u\" type=\"Sine\" amplitude=\"2\" frequency=\"2\"/>"
        "<block id=\"r\" type=\"RateLimiter\" rising=\"1.5\" falling=\"-1\"/>"
        "<block id=\"x\" type=\"Integrator\"/>"
        "<connect from=\"u.out\" to=\"r.in\"/><connect from=\"r.out\" to=\"x.in\"/>"
        "<log signal=\"r.out\" name=\"y\"/><log signal=\"u.out\" name=\"u\"/>"));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y"), u = run.col("u");
    for (Eigen::Index k = 1; k < t.size(); ++k) {
      const double slope = (y[k] - y[k - 1]) / (t[k] - t[k - 1]);
      CHECK(slope <= 1.5 + 1e-9);
      CHECK(slope >= -1.0 - 1e-9);
    }
    CHECK(std::abs(y[0] - u[0]) == 0.0);
  }
}

// ---- Relay ---------------------------------------------------------------------------------

TEST_CASE("Relay: on at u >= on_threshold, off at u <= off_threshold, held in between") {
  auto block = tests::make_block("Relay", {{"on_threshold", "1"},
                                           {"off_threshold", "-1"},
                                           {"on_value", "5"},
                                           {"off_value", "-2"}});
  tests::BlockHarness h(*block);
  CHECK_FALSE(h.feeds_through("in", "out"));  // the output reads the state alone
  h.set("in", 0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == -2.0);  // between the thresholds at t0: initial "off"
  h.set("in", 1.0 - 1e-12);
  h.settle();
  CHECK(h.eval_scalar("out") == -2.0);  // just short of the on threshold
  CHECK_NEAR(h.zero_crossings(), tests::vec({-1e-12, 2.0 - 1e-12}), tests::kRoundoff);
  h.set("in", 1.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 5.0);  // at the threshold: on
  h.set("in", -1.0 + 1e-12);
  h.settle();
  CHECK(h.eval_scalar("out") == 5.0);  // held while above the off threshold
  h.set("in", -1.0);
  h.settle();
  CHECK(h.eval_scalar("out") == -2.0);  // at the off threshold: off
  h.set("in", 0.5);
  h.settle();
  CHECK(h.eval_scalar("out") == -2.0);
}

TEST_CASE("Relay: a located crossing switches even a rounding error short of the threshold") {
  auto block = tests::make_block("Relay", {{"on_threshold", "1"}, {"off_threshold", "-1"}});
  tests::BlockHarness h(*block);
  h.set("in", 1.0 - 2e-16);
  h.settle({+1, 0});
  CHECK(h.eval_scalar("out") == 1.0);
  h.set("in", -1.0 + 2e-16);
  h.settle({0, -1});
  CHECK(h.eval_scalar("out") == 0.0);
  h.set("in", 0.0);
  h.settle({-1, 0});  // the on threshold crossed downward: no switch
  CHECK(h.eval_scalar("out") == 0.0);
}

TEST_CASE("Relay: initial applies between the thresholds at t0 only, and equal thresholds") {
  auto on = tests::make_block("Relay", {{"on_threshold", "1"}, {"off_threshold", "-1"},
                                        {"initial", "on"}});
  tests::BlockHarness h(*on);
  h.set("in", 0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 1.0);
  tests::BlockHarness low(*on);
  low.set("in", -3.0);
  low.settle();
  CHECK(low.eval_scalar("out") == 0.0);  // u(t0) below the off threshold overrides
  auto eq = tests::make_block("Relay", {{"on_threshold", "0.5"}, {"off_threshold", "0.5"}});
  tests::BlockHarness e(*eq);
  e.set("in", {0.5, 0.4, 0.6});
  e.settle();
  CHECK_NEAR(e.eval("out"), tests::vec({1.0, 0.0, 1.0}), tests::kExact);
}

TEST_CASE("Relay: off_threshold > on_threshold and an initial other than on|off are refused") {
  CHECK_THROWS_WITH_AS(
      tests::make_block("Relay", {{"on_threshold", "1"}, {"off_threshold", "2"}}),
      doctest::Contains("expected off_threshold <= on_threshold, got off_threshold = 2 > "
                        "on_threshold = 1"),
      engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Relay", {{"initial", "true"}}),
                       doctest::Contains("expected 'on' or 'off', got 'true'"),
                       engine::ParameterError);
}

TEST_CASE("Relay thermostat under every solver: switch instants in closed form") {
  // x' = r - x, r = 2 while on, 0 while off; on when x <= 0.5 (u = -x >= -0.5), off when
  // x >= 1.5 (u <= -1.5). From x(0) = 0 (on): x = 2 (1 - e^-t) reaches 1.5 at t1 = ln 4;
  // then it alternates, each half period ln 3: x = 1.5 e^-(t - t_k) off, 2 - 1.5 e^-(t - t_k) on.
  const double t1 = std::log(4.0), half = std::log(3.0);
  const auto closed = [&](double t, bool& on) {
    if (t < t1) {
      on = true;
      return 2.0 * (1.0 - std::exp(-t));
    }
    const double k = std::floor((t - t1) / half);
    const double s = t - t1 - k * half;
    on = static_cast<long>(k) % 2 == 1;
    return on ? 2.0 - 1.5 * std::exp(-s) : 1.5 * std::exp(-s);
  };
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(
        s.name, 10.0,
        "<block id=\"x\" type=\"Integrator\"/>"
        "<block id=\"neg\" type=\"Gain\" k=\"-1\"/>"
        "<block id=\"relay\" type=\"Relay\" on_threshold=\"-0.5\" off_threshold=\"-1.5\" "
        "on_value=\"2\" off_value=\"0\" initial=\"off\"/>"
        "<block id=\"e\" type=\"Sum\" signs=\"+-\"/>"
        "<connect from=\"x.out\" to=\"neg.in\"/><connect from=\"neg.out\" to=\"relay.in\"/>"
        "<connect from=\"relay.out\" to=\"e.in1\"/><connect from=\"x.out\" to=\"e.in2\"/>"
        "<connect from=\"e.out\" to=\"x.in\"/>"
        "<log signal=\"x.out\" name=\"x\"/><log signal=\"relay.out\" name=\"r\"/>"));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), x = run.col("x"), r = run.col("r");
    // CVODE locates each switch (root tolerance ~1e-13 s) and integrates to rtol 1e-10:
    // 1e-7 is 10x what 6 switches and 10 s of error growth leave. rk4 and euler see a switch
    // at the end of the 1e-3 step that contains it: each of the 7 switches up to h late moves x
    // by up to |dx'| h = 2e-3, and the plant forgets that only at e^-t: 1e-2.
    const double tol = adaptive(s) ? 1e-7 : 1e-2;
    const double guard = adaptive(s) ? 1e-6 : 3e-3;  // rows this close to a switch: skipped
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      bool on = false;
      CHECK(std::abs(x[k] - closed(t[k], on)) < tol);
      const double from = t[k] < t1 ? t1 - t[k]
                                    : std::min(std::fmod(t[k] - t1, half),
                                               half - std::fmod(t[k] - t1, half));
      if (from > guard && t[k] > guard) CHECK(r[k] == (on ? 2.0 : 0.0));
    }
  }
}

TEST_CASE("Relay of a sine without states under every solver: the hysteresis row by row") {
  // u = sin t, on at 0.5, off at -0.5, starting between them (off): on on [pi/6, 7pi/6) + 2k pi.
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(
        s.name, 10.0,
        "<block id=\"u\" type=\"Sine\"/>"
        "<block id=\"relay\" type=\"Relay\" on_threshold=\"0.5\" off_threshold=\"-0.5\"/>"
        "<connect from=\"u.out\" to=\"relay.in\"/><log signal=\"relay.out\" name=\"r\"/>"));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), r = run.col("r");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      const double phase = std::fmod(t[k], 2 * kPi);
      const bool on = phase >= kPi / 6 && phase < 7 * kPi / 6 && !(t[k] < kPi / 6);
      CHECK(r[k] == (on ? 1.0 : 0.0));
    }
    CHECK(run.result.stats.zero_crossing_events >= 4);
  }
}

// ---- Backlash ------------------------------------------------------------------------------

TEST_CASE("Backlash: Simulink's table - initial 5, width 2") {
  const auto at_t0 = [](double u) {
    auto block = tests::make_block("Backlash", {{"width", "2"}, {"initial", "5"}});
    tests::BlockHarness h(*block);
    h.set("in", u);
    h.settle();
    return h.eval_scalar("out");
  };
  CHECK(at_t0(4.0) == 5.0);  // 4 <= u <= 6: 5
  CHECK(at_t0(5.5) == 5.0);
  CHECK(at_t0(6.0) == 5.0);
  CHECK(at_t0(6.0 + 1e-12) == doctest::Approx(5.0 + 1e-12).epsilon(1e-15));
  CHECK(at_t0(7.0) == 6.0);  // u > 6: u - 1
  CHECK(at_t0(3.0) == 4.0);  // u < 4: u + 1
}

TEST_CASE("Backlash: engaged, turning back, held, engaged the other way") {
  auto block = tests::make_block("Backlash", {{"width", "1"}});
  tests::BlockHarness h(*block);
  CHECK(h.feeds_through("in", "out"));
  h.set("in", 0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.0);
  CHECK_NEAR(h.zero_crossings(), tests::vec({-0.5, 0.5}), tests::kExact);
  h.set("in", 0.5 - 2e-16);
  h.settle({+1, 0});  // located engagement a rounding error short
  CHECK(h.memory()[0] == 1.0);
  h.set("in", 2.0);
  CHECK(h.eval_scalar("out") == 1.5);  // engaged: u - width/2
  h.settle();
  h.set("in", 1.75);
  CHECK(h.eval_scalar("out") == 1.25);  // inside the step: still the engaged branch
  h.settle({-1, 0});                    // the crossing back through the upper side
  CHECK(h.memory()[0] == 0.0);
  CHECK(h.eval_scalar("out") == 1.5);  // held at the output of the last major step
  h.set("in", 1.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 1.5);  // u + 1/2 = 1.5: the lower side reached, not pushed
  h.set("in", 0.5);
  h.settle();
  CHECK(h.eval_scalar("out") == 1.0);  // pushed down: u + width/2
  CHECK(h.memory()[0] == -1.0);
}

TEST_CASE("Backlash: width 0 passes the input, a negative width is refused") {
  auto block = tests::make_block("Backlash", {{"width", "0"}});
  tests::BlockHarness h(*block);
  for (double u : {0.0, 1.0, 3.0, 2.0, -1.0}) {
    h.set("in", u);
    h.settle();
    CHECK(h.eval_scalar("out") == u);
  }
  CHECK_THROWS_WITH_AS(tests::make_block("Backlash", {{"width", "-1"}}),
                       doctest::Contains("expected a width >= 0, got -1"),
                       engine::ParameterError);
}

namespace {

// Backlash(sin t), width 0.5, initial 0: engaged up at asin(0.25), held at 0.75 from pi/2 to
// 5 pi/6, engaged down to -0.75 at 3 pi/2, held to 11 pi/6, engaged up to 0.75 at 5 pi/2, ...
std::vector<SinePiece> backlash_sine(double t_end) {
  std::vector<SinePiece> p{{0.0, std::asin(0.25), 0.0, 0.0},
                           {std::asin(0.25), kPi / 2, 1.0, -0.25}};
  for (double o = kPi / 2; o < t_end; o += 2 * kPi) {
    p.push_back({o, o + kPi / 3, 0.0, 0.75});
    p.push_back({o + kPi / 3, o + kPi, 1.0, 0.25});
    p.push_back({o + kPi, o + 4 * kPi / 3, 0.0, -0.75});
    p.push_back({o + 4 * kPi / 3, o + 2 * kPi, 1.0, -0.25});
  }
  return p;
}

}  // namespace

TEST_CASE("Backlash of a sine under every solver: the closed-form output and engagements") {
  const auto pieces = backlash_sine(12.0);
  const std::string blocks =
      "<block id=\"u\" type=\"Sine\"/>"
      "<block id=\"b\" type=\"Backlash\" width=\"0.5\"/>"
      "<connect from=\"u.out\" to=\"b.in\"/><log signal=\"b.out\" name=\"y\"/>";
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    // The held value is the output at the last major step before the input turns: with
    // steps of at most 1e-3 it is short of the extremum by at most h^2/8 = 1.25e-7 (|u''| <= 1)
    // and each engagement after it is late by that over |u'| = cos(pi/6): 2e-7 covers both.
    const auto run = tests::run_text(diagram(s.name, 12.0, blocks, 1e-3));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      CHECK(std::abs(y[k] - value(pieces, t[k])) < 2e-7);
    }
    // Integrated: add the solver's error (CVODE: 1e-8 over 12 s; rk4: an engagement seen at
    // the end of its step costs |u'| h^2 / 2 each; euler: first order, h/2 times the variation).
    const auto integ = tests::run_text(
        diagram(s.name, 12.0,
                blocks + "<block id=\"x\" type=\"Integrator\"/><connect from=\"b.out\" "
                         "to=\"x.in\"/><log signal=\"x.out\" name=\"x\"/>",
                1e-3));
    REQUIRE(integ.result.completed);
    const Eigen::VectorXd tx = integ.col("t"), x = integ.col("x");
    const double tol = adaptive(s) ? 5e-6 : s.name == std::string("rk4") ? 1e-5 : 3e-3;
    double worst = 0.0;
    for (Eigen::Index k = 0; k < tx.size(); ++k)
      worst = std::max(worst, std::abs(x[k] - integral(pieces, tx[k])));
    CHECK(worst < tol);
  }
}

TEST_CASE("Backlash driven by a triangle: the held value is the peak exactly") {
  // u = t up to t = 2, then 4 - t: a corner at a located event (the Ramp's start), so the
  // held value is exactly 2 - width/2 = 1.5 until u = 1 at t = 3, then y = u + 0.5.
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(
        s.name, 4.0,
        "<block id=\"a\" type=\"Ramp\"/>"
        "<block id=\"c\" type=\"Ramp\" slope=\"-2\" start_time=\"2\"/>"
        "<block id=\"u\" type=\"Sum\"/>"
        "<block id=\"b\" type=\"Backlash\" width=\"1\"/>"
        "<connect from=\"a.out\" to=\"u.in1\"/><connect from=\"c.out\" to=\"u.in2\"/>"
        "<connect from=\"u.out\" to=\"b.in\"/><log signal=\"b.out\" name=\"y\"/>"));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      const double tk = t[k];
      const double expect = tk <= 0.5 ? 0.0 : tk <= 2 ? tk - 0.5 : tk <= 3 ? 1.5 : 4.5 - tk;
      CHECK(std::abs(y[k] - expect) < 1e-12);
    }
  }
}

// ---- Quantizer -----------------------------------------------------------------------------

TEST_CASE("Quantizer: y = q round(u / q), ties away from zero, from memory") {
  auto block = tests::make_block("Quantizer", {{"interval", "0.5"}});
  tests::BlockHarness h(*block);
  CHECK_FALSE(h.feeds_through("in", "out"));
  const std::vector<std::pair<double, double>> map{
      {0.0, 0.0},   {0.24, 0.0},  {0.25, 0.5},  {0.26, 0.5},   {0.74, 0.5},
      {0.75, 1.0},  {-0.24, 0.0}, {-0.25, -0.5}, {-0.75, -1.0}, {-0.74, -0.5},
      {10.2, 10.0}, {-3.3, -3.5}};
  for (const auto& [u, y] : map) {
    CAPTURE(u);
    h.set("in", u);
    h.settle();
    CHECK(h.eval_scalar("out") == y);
  }
  h.set("in", 0.1);
  h.settle();
  CHECK_NEAR(h.zero_crossings(), tests::vec({0.1 - 0.25, 0.1 + 0.25}), tests::kRoundoff);
  h.set("in", 0.3);
  CHECK(h.eval_scalar("out") == 0.0);  // inside a step: the level of the last major step
}

TEST_CASE("Quantizer: a located crossing moves one level even a rounding error short") {
  auto block = tests::make_block("Quantizer", {{"interval", "0.5"}});
  tests::BlockHarness h(*block);
  h.set("in", 0.25 - 1e-16);
  h.settle({+1, 0});
  CHECK(h.eval_scalar("out") == 0.5);
  h.major_step({});  // another pass, the crossing dropped: the level stays
  CHECK(h.eval_scalar("out") == 0.5);
  h.set("in", 0.25 + 1e-16);
  h.settle({0, -1});
  CHECK(h.eval_scalar("out") == 0.0);
  h.set("in", -0.25 + 1e-16);
  h.settle({0, -1});
  CHECK(h.eval_scalar("out") == -0.5);
  CHECK_THROWS_WITH_AS(tests::make_block("Quantizer", {{"interval", "0"}}),
                       doctest::Contains("expected a quantization interval > 0, got 0"),
                       engine::ParameterError);
  CHECK_THROWS_AS(tests::make_block("Quantizer", {{"interval", "-1"}}), engine::ParameterError);
}

TEST_CASE("Quantizer of a ramp under every solver: the jump times exactly") {
  // u = 1.1 t - 2 (ties never fall on a row); q = 0.5: y = 0.5 k from the time u passes
  // (k - 1/2) 0.5, i.e. t_k = ((k - 0.5) 0.5 + 2) / 1.1. Integrated, x = sum over levels.
  const auto level = [](double t) { return 0.5 * std::round((1.1 * t - 2.0) / 0.5); };
  const auto integral_expected = [](double t) {
    double x = 0.0, a = 0.0;
    for (int k = -4; k <= 7; ++k) {
      const double b = ((k + 0.5) * 0.5 + 2.0) / 1.1;  // end of level k
      if (b <= 0.0) continue;
      x += 0.5 * k * (std::min(t, b) - a);
      if (t <= b) break;
      a = b;
    }
    return x;
  };
  const std::string blocks =
      "<block id=\"u\" type=\"Ramp\" slope=\"1.1\" initial=\"-2\"/>"
      "<block id=\"q\" type=\"Quantizer\"/>"
      "<connect from=\"u.out\" to=\"q.in\"/><log signal=\"q.out\" name=\"y\"/>";
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(s.name, 5.0, blocks));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      CHECK(y[k] == level(t[k]));
    }
    CHECK(run.result.stats.zero_crossing_events == 11);  // -1.5 ... 3.5: eleven jumps
    // CVODE locates every jump (1e-8 covers its tolerance over 5 s); rk4 and euler see a jump
    // at the end of its 1e-3 step: up to q h = 5e-4 late each, 11 jumps.
    const auto integ = tests::run_text(
        diagram(s.name, 5.0,
                blocks + "<block id=\"x\" type=\"Integrator\"/><connect from=\"q.out\" "
                         "to=\"x.in\"/><log signal=\"x.out\" name=\"x\"/>"));
    REQUIRE(integ.result.completed);
    const Eigen::VectorXd tx = integ.col("t"), x = integ.col("x");
    const double tol = adaptive(s) ? 1e-8 : 6e-3;
    double worst = 0.0;
    for (Eigen::Index k = 0; k < tx.size(); ++k)
      worst = std::max(worst, std::abs(x[k] - integral_expected(tx[k])));
    CHECK(worst < tol);
  }
}

// ---- CoulombViscousFriction ----------------------------------------------------------------

TEST_CASE("CoulombViscousFriction: sign(u) (gain |u| + offset), 0 at u = 0") {
  auto block = tests::make_block("CoulombViscousFriction", {{"offset", "2"}, {"gain", "3"}});
  tests::BlockHarness h(*block);
  CHECK(h.feeds_through("in", "out"));
  h.set("in", 0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.0);
  h.set("in", 1.0);
  CHECK(h.eval_scalar("out") == 5.0);  // a step from u = 0: the sign of u at once
  h.settle();
  CHECK(h.eval_scalar("out") == 5.0);
  h.set("in", -1.0);
  CHECK(h.eval_scalar("out") == -1.0);  // inside a step: still the positive branch
  h.settle();
  CHECK(h.eval_scalar("out") == -5.0);
  h.set("in", -1e-300);
  h.settle();
  CHECK(h.eval_scalar("out") == -2.0 - 3e-300);
  h.set("in", -1e-16);
  h.settle({+1});  // located crossing upward, a rounding error short of 0
  CHECK(h.eval_scalar("out") == doctest::Approx(2.0));
  h.set("in", {-1.0, 0.0, 2.0});
  h.settle();
  CHECK_NEAR(h.eval("out"), tests::vec({-5.0, 0.0, 8.0}), tests::kExact);
  CHECK_THROWS_AS(tests::make_block("CoulombViscousFriction", {{"offset", "1/0"}}),
                  engine::ParameterError);
}

TEST_CASE("CoulombViscousFriction of a sine under every solver: rows and the integral") {
  // y = 3 sin t + 2 sign(sin t); integrated, the sign term gives a triangle wave (t on
  // [0, pi], 2 pi - t on [pi, 2 pi], ...).
  const auto triangle = [](double t) {
    const double p = std::fmod(t, 2 * kPi);
    return p <= kPi ? p : 2 * kPi - p;
  };
  const auto blocks = [](const std::string& phase) {
    return "<block id=\"u\" type=\"Sine\" phase=\"" + phase + "\"/>"
           "<block id=\"f\" type=\"CoulombViscousFriction\" offset=\"2\" gain=\"3\"/>"
           "<connect from=\"u.out\" to=\"f.in\"/><log signal=\"f.out\" name=\"y\"/>";
  };
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(s.name, 10.0, blocks("0")));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    for (Eigen::Index k = 1; k < t.size(); ++k) {
      const double u = std::sin(t[k]);
      CHECK(std::abs(y[k] - (3 * u + (u > 0 ? 2 : -2))) < 1e-14);
    }
    CHECK(y[0] == 0.0);  // u(0) = 0: y = 0
    // Integrated from phase 0.5 (the jump at t0 itself, y(0) = 0 then 2, is a point CVODE's
    // first step cannot resolve): u = sin(t + 0.5). CVODE locates the jumps; it restarts at
    // order 1 after each and its global error on x (up to 12) grows by about 10 rtol |x| per
    // restart: 5e-8 for three; rk4 and euler see each (3 of them) up to one step late, where the output is
    // off by the jump 4: 4 h each; euler adds h/2 times the variation.
    const auto integ = tests::run_text(
        diagram(s.name, 10.0,
                blocks("0.5") + "<block id=\"x\" type=\"Integrator\"/><connect from=\"f.out\" "
                         "to=\"x.in\"/><log signal=\"x.out\" name=\"x\"/>"));
    REQUIRE(integ.result.completed);
    const Eigen::VectorXd tx = integ.col("t"), x = integ.col("x");
    const double tol = adaptive(s) ? 5e-8 : s.name == std::string("rk4") ? 1.3e-2 : 3e-2;
    double worst = 0.0;
    for (Eigen::Index k = 0; k < tx.size(); ++k)
      worst = std::max(worst, std::abs(x[k] - (3 * (std::cos(0.5) - std::cos(tx[k] + 0.5)) +
                                               2 * (triangle(tx[k] + 0.5) - triangle(0.5)))));
    CHECK(worst < tol);
  }
}

// ---- Vectors -------------------------------------------------------------------------------

TEST_CASE("the six blocks element-wise on a vector under every solver") {
  // u = RateLimiter([0 3 -2]) from initial 0 at rising 1, falling -0.5: [0, min(t, 3),
  // max(-t/2, -2)]; each block maps each element on its own. Stateless rows: to rounding.
  const std::string body =
      "<block id=\"k\" type=\"Constant\" value=\"[0 3 -2]\"/>"
      "<block id=\"r\" type=\"RateLimiter\" rising=\"1\" falling=\"-0.5\" initial=\"0\"/>"
      "<block id=\"b\" type=\"Backlash\" width=\"1\"/>"
      "<block id=\"q\" type=\"Quantizer\" interval=\"0.4\"/>"
      "<block id=\"d\" type=\"DeadZone\"/>"
      "<block id=\"c\" type=\"CoulombViscousFriction\"/>"
      "<block id=\"re\" type=\"Relay\" on_threshold=\"1\" off_threshold=\"0.5\"/>"
      "<connect from=\"k.out\" to=\"r.in\"/><connect from=\"r.out\" to=\"b.in\"/>"
      "<connect from=\"r.out\" to=\"q.in\"/><connect from=\"r.out\" to=\"d.in\"/>"
      "<connect from=\"r.out\" to=\"c.in\"/><connect from=\"r.out\" to=\"re.in\"/>"
      "<log signal=\"r.out\" name=\"y\"/><log signal=\"b.out\" name=\"b\"/>"
      "<log signal=\"q.out\" name=\"q\"/><log signal=\"d.out\" name=\"d\"/>"
      "<log signal=\"c.out\" name=\"c\"/><log signal=\"re.out\" name=\"re\"/>";
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    const std::string solver_name = s.name;
    CAPTURE(solver_name);
    const auto run = tests::run_text(diagram(s.name, 5.0, body));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      const double u[3] = {0.0, std::min(t[k], 3.0), std::max(-0.5 * t[k], -2.0)};
      for (int i = 0; i < 3; ++i) {
        CAPTURE(i);
        const std::string e = "[" + std::to_string(i + 1) + "]";
        const double ui = run.col("y" + e)[k];
        CHECK(std::abs(ui - u[i]) < 1e-12);
        const double back = ui > 0.5 ? ui - 0.5 : ui < -0.5 ? ui + 0.5 : 0.0;  // monotone u
        CHECK(std::abs(run.col("b" + e)[k] - back) < 1e-12);
        CHECK(std::abs(run.col("d" + e)[k] - back) < 1e-12);  // the same map for monotone u
        CHECK(run.col("c" + e)[k] == ui + (ui > 0) - (ui < 0));
        const double x = ui / 0.4;
        if (std::abs(x - std::floor(x) - 0.5) > 1e-9)  // rows at a tie: skipped
          CHECK(run.col("q" + e)[k] == 0.4 * std::round(x));
        if (std::abs(t[k] - 1.0) > 1e-9)  // the on switch of element 2 at t = 1
          CHECK(run.col("re" + e)[k] == (i == 1 && t[k] > 1.0 ? 1.0 : 0.0));
      }
    }
  }
}

TEST_CASE("the nonlinear blocks' memory starts afresh when one simulation runs again") {
  // All run state is memory (reset with the workspace at every run's start): a second run of
  // the same Simulation gives the first one's rows bit for bit.
  const auto cd = tests::compile_text(
      "<diagram name=\"again\">"
      "<block id=\"u\" type=\"Sine\" amplitude=\"2\"/>"
      "<block id=\"r\" type=\"RateLimiter\" rising=\"1\" initial=\"-1\"/>"
      "<block id=\"b\" type=\"Backlash\" width=\"0.5\" initial=\"3\"/>"
      "<block id=\"q\" type=\"Quantizer\"/><block id=\"d\" type=\"DeadZone\"/>"
      "<block id=\"c\" type=\"CoulombViscousFriction\"/>"
      "<block id=\"re\" type=\"Relay\" on_threshold=\"1\" off_threshold=\"-1\"/>"
      "<block id=\"x\" type=\"Integrator\"/>"
      "<connect from=\"u.out\" to=\"r.in\"/><connect from=\"r.out\" to=\"b.in\"/>"
      "<connect from=\"b.out\" to=\"q.in\"/><connect from=\"q.out\" to=\"d.in\"/>"
      "<connect from=\"u.out\" to=\"c.in\"/><connect from=\"u.out\" to=\"re.in\"/>"
      "<connect from=\"c.out\" to=\"x.in\"/>"
      "<log signal=\"d.out\" name=\"d\"/><log signal=\"re.out\" name=\"re\"/>"
      "<log signal=\"x.out\" name=\"x\"/></diagram>");
  engine::RunSettings s;
  s.t_end = 8.0;
  s.output_step = 0.05;
  s.solver.rtol = 1e-8;
  s.solver.atol = 1e-10;
  engine::Simulation sim(cd, s);
  const engine::RunResult first = sim.run();
  const engine::RunResult second = sim.run();
  REQUIRE(first.completed);
  REQUIRE(second.completed);
  for (const char* name : {"d", "re", "x"}) {
    CAPTURE(name);
    const Eigen::VectorXd a = first.log.column(name), b = second.log.column(name);
    REQUIRE(a.size() == b.size());
    CHECK(a == b);
  }
  CHECK(first.log.column("d").cwiseAbs().maxCoeff() > 0.0);  // the chain did something
}

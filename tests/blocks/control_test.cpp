// Tests of the control blocks (blocks/control/): Pid, WrapAngle, FirstOrder,
// BackwardDifference. Closed-loop cases run whole diagrams (Step, Sum, TransferFcn from the
// basic library) against closed-form responses.

#include <cmath>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/control/backward_difference.h"
#include "engine/loading/create_block.h"
#include "blocks/control/first_order.h"
#include "blocks/control/pid.h"
#include "blocks/control/wrap_angle.h"
#include "blocks/register_all.h"
#include "engine/loading/attributes.h"
#include "engine/compiling/compile.h"
#include "engine/loading/expression.h"
#include "engine/model/registry.h"
#include "engine/running/simulation.h"
#include "engine/loading/xml_loader.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

namespace {

using Strings = std::vector<std::string>;
using engine::Shape;
constexpr double kPi = std::numbers::pi;

// The whole block library (the control blocks declare their types beside their blocks).
const engine::Registry& registry() {
  static const engine::Registry reg = [] {
    engine::Registry r;
    blocks::register_all(r);
    return r;
  }();
  return reg;
}

struct Run {
  engine::RunResult result;
  Eigen::VectorXd final_state;
  std::vector<std::string> state_names;
  Eigen::VectorXd col(const std::string& name) const { return result.log.column(name); }
  double state(const std::string& name) const {
    for (std::size_t i = 0; i < state_names.size(); ++i)
      if (state_names[i] == name)
        return final_state[static_cast<Eigen::Index>(i)];
    FAIL("no state " << name);
    return 0.0;
  }
};

// Load, compile and run a diagram with this file's registry (tests/support/run_diagram.cpp).
Run run(const std::string& attrs, const std::string& body) {
  const std::string xml = "<diagram name=\"t\" " + attrs + ">\n" + body + "</diagram>\n";
  std::shared_ptr<engine::Diagram> d = engine::load_diagram_text(xml, "test.xml", registry());
  const auto cd = engine::compile(d);
  engine::Simulation sim(cd, engine::resolve_settings(d->settings, {}, "test.xml"));
  Run r;
  r.result = sim.run();
  r.final_state = sim.final_state();
  r.state_names = cd->state_names;
  return r;
}

std::string num(double v) {
  return engine::format_value(Eigen::MatrixXd::Constant(1, 1, v));
}

// Closed loop r -> Sum(+-) -> Pid -> plant 1/(tau s + 1) -> y, r a unit step at t = 0.
std::string pid_loop(const std::string& pid_attrs, double tau, const std::string& extra = "") {
  return R"(<block id="r" type="Step" time="0" before="0" after="1"/>
    <block id="sum" type="Sum" signs="+-"/>
    <block id="pid" type="Pid" )" +
         pid_attrs + R"(/>
    <block id="plant" type="TransferFcn" num="[1]" den="[)" +
         num(tau) + R"( 1]"/>
    <connect from="r.out" to="sum.in1"/>
    <connect from="plant.out" to="sum.in2"/>
    <connect from="sum.out" to="pid.e"/>
    <connect from="pid.u" to="plant.in"/>
    <log signal="plant.out" name="y"/>
    <log signal="pid.u" name="u"/>
    )" + extra;
}

const std::string kTight = R"(solver="cvode-bdf" rtol="1e-10" atol="1e-12")";

}  // namespace

// ---- Pid: ports, algebra, parameters ---------------------------------------------------------

TEST_CASE("Pid: ports - feedthrough e -> u exactly when kp or kd is non-zero") {
  auto p = tests::make_block("Pid", {{"kp", "2"}});
  tests::BlockHarness h(*p);
  CHECK(h.input_names() == Strings{"e"});
  CHECK(h.output_names() == Strings{"u"});
  CHECK(h.feeds_through("e", "u"));
  auto d = tests::make_block("Pid", {{"kd", "0.1"}});
  CHECK(tests::BlockHarness(*d).feeds_through("e", "u"));
  auto i = tests::make_block("Pid", {{"ki", "3"}});
  CHECK_FALSE(tests::BlockHarness(*i).feeds_through("e", "u"));  // u = I: a pure integrator
  auto di = tests::make_block("Pid", {{"ki", "3"}, {"period", "0.01"}});
  CHECK_FALSE(tests::BlockHarness(*di).feeds_through("e", "u"));
  auto dp = tests::make_block("Pid", {{"kp", "1"}, {"period", "0.01"}});
  CHECK(tests::BlockHarness(*dp).feeds_through("e", "u"));  // u[k] uses e[k]
}

TEST_CASE("Pid: default path is u = 0 with one state (integral) and no modes") {
  auto p = tests::make_block("Pid", {});
  tests::BlockHarness h(*p);
  h.set("e", 3.0);
  CHECK(h.eval_scalar("u") == 0.0);
  CHECK(h.states().size() == 1);
  CHECK(h.memory().size() == 0);
  CHECK(h.zero_crossings().size() == 0);
}

TEST_CASE("Pid: u = Kp e + I + N (Kd e - F), I' = Ki e, F' = N (Kd e - F) - element-wise") {
  const double kp = 2, ki = 3, kd = 0.5, n = 10;
  auto p = tests::make_block("Pid", {{"kp", "2"}, {"ki", "3"}, {"kd", "0.5"}, {"n", "10"}});
  tests::BlockHarness h(*p);
  h.set("e", {0.4, -1.0});
  CHECK(h.output_shape("u") == Shape::vector(2));
  const Eigen::VectorXd I = tests::vec({0.1, 0.2}), F = tests::vec({0.05, -0.3});
  Eigen::VectorXd x(4);
  x << I, F;
  h.set_states(x);
  const Eigen::VectorXd e = tests::vec({0.4, -1.0});
  const Eigen::VectorXd u = kp * e + I + n * (kd * e - F);
  CHECK_NEAR(h.eval("u"), u, tests::kRoundoff);
  Eigen::VectorXd xdot(4);
  xdot << ki * e, n * (kd * e - F);
  CHECK_NEAR(h.derivatives(), xdot, tests::kRoundoff);
}

TEST_CASE("Pid: rejected parameters name the attribute and what was expected") {
  using doctest::Contains;
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"n", "0"}}), Contains("N > 0"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"lower", "1"}, {"upper", "1"}}),
                       Contains("expected lower < upper, got lower = 1, upper = 1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"period", "-0.1"}}), Contains("got -0.1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"offset", "0.1"}}), Contains("needs a discrete PID"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"kd", "1"}, {"n", "300"}, {"period", "0.01"}}),
                       Contains("expected n * period < 2"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"anti_windup", "back"}}),
                       Contains("expected 'clamping' or 'none', got 'back'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Pid", {{"kp", "1"}, {"kq", "1"}}), Contains("unknown attribute 'kq'"),
                       engine::ParameterError);
}

TEST_CASE("Pid continuous limits: saturation and clamping modes at major steps") {
  // e = 2, I = 0: v = 2 > upper = 1 and Ki e > 0 -> saturated high and clamped.
  auto p = tests::make_block("Pid", {{"kp", "1"}, {"ki", "1"}, {"lower", "-1"}, {"upper", "1"}});
  tests::BlockHarness h(*p);
  h.set("e", 2.0);
  CHECK(h.memory().size() == 2);          // saturation, clamped
  CHECK(h.zero_crossings().size() == 3);  // upper, lower, integrand
  CHECK(h.eval_scalar("u") == 2.0);       // linear mode until the major step decides
  h.settle();
  CHECK_NEAR(h.memory(), tests::vec({1.0, 1.0}), tests::kExact);
  CHECK(h.eval_scalar("u") == 1.0);
  CHECK(h.derivatives()[0] == 0.0);                                     // clamped: I' = 0
  CHECK_NEAR(h.zero_crossings(), tests::vec({1.0, 3.0, 2.0}), tests::kExact);  // v - 1, v + 1, Ki e
  // v still above the limit but the error reverses sign: the integrator unwinds.
  h.set_states(tests::vec({3.0}));
  h.set("e", -0.5);
  h.settle();
  CHECK_NEAR(h.memory(), tests::vec({1.0, 0.0}), tests::kExact);
  CHECK(h.derivatives()[0] == -0.5);
  // A located falling crossing of 'upper' returns to the linear mode even at v = upper.
  h.set_states(tests::vec({1.5}));  // v = -0.5 + 1.5 = 1
  h.settle({-1, 0, 0});
  CHECK_NEAR(h.memory(), tests::vec({0.0, 0.0}), tests::kExact);
  CHECK(h.eval_scalar("u") == 1.0);
  // Lower limit.
  h.set_states(tests::vec({-2.0}));
  h.settle();
  CHECK_NEAR(h.memory(), tests::vec({-1.0, 1.0}), tests::kExact);  // Ki e < 0 drives v further down
  CHECK(h.eval_scalar("u") == -1.0);
}

TEST_CASE("Pid discrete: forward-Euler updates, u[k] = sat(v[k]), clamping at the hit") {
  const double T = 0.01, kp = 2, ki = 5, kd = 0.1, n = 50;
  auto p = tests::make_block("Pid", {{"kp", "2"},
                        {"ki", "5"},
                        {"kd", "0.1"},
                        {"n", "50"},
                        {"period", "0.01"},
                        {"upper", "1.5"},
                        {"x0", "0.2"}});
  CHECK(p->sample_time().is_discrete());
  CHECK(p->sample_time().period == T);
  tests::BlockHarness h(*p);
  h.set("e", 0.3);
  CHECK_NEAR(h.discrete_states(), tests::vec({0.2, 0.0}), tests::kExact);
  const double d0 = n * (kd * 0.3 - 0.0), v0 = kp * 0.3 + 0.2 + d0;  // 0.6 + 0.2 + 1.5 = 2.3
  CHECK(h.eval_scalar("u") == 1.5);                                  // saturated
  CHECK(v0 > 1.5);
  // Saturated with Ki e > 0: I is held; F advances by T D.
  CHECK_NEAR(h.update_discrete(), tests::vec({0.2, T * d0}), tests::kRoundoff);
  // Small error: linear, both integrate.
  h.set("e", 0.01);
  const double F1 = T * d0, d1 = n * (kd * 0.01 - F1), v1 = kp * 0.01 + 0.2 + d1;
  CHECK_NEAR(h.eval("u"), tests::vec({v1}), tests::kRoundoff);
  CHECK_NEAR(h.update_discrete(), tests::vec({0.2 + T * ki * 0.01, F1 + T * d1}), tests::kRoundoff);
  // Without clamping the saturated integrator keeps integrating.
  auto q = tests::make_block(
      "Pid",
      {{"ki", "5"}, {"period", "0.01"}, {"upper", "0.1"}, {"x0", "0.2"}, {"anti_windup", "none"}});
  tests::BlockHarness g(*q);
  g.set("e", 1.0);
  CHECK(g.eval_scalar("u") == 0.1);
  CHECK_NEAR(g.update_discrete(), tests::vec({0.2 + T * 5.0}), tests::kRoundoff);
}

// ---- Pid: closed-loop responses ---------------------------------------------------------------

TEST_CASE("Pid P control of 1/(tau s + 1): y = Kp/(1 + Kp) (1 - exp(-(1 + Kp) t / tau))") {
  const double kp = 3, tau = 0.5, rtol = 1e-10, atol = 1e-12;
  const Run r = run(R"(t_end="3" output_step="0.01" )" + kTight, pid_loop(R"(kp="3")", tau));
  REQUIRE(r.result.completed);
  const Eigen::ArrayXd t = r.col("t").array();
  const Eigen::VectorXd exact = kp / (1 + kp) * (1 - (-(1 + kp) * t / tau).exp());
  // Stable linear loop: the global error stays within 10x the local tolerance (solver_tol).
  CHECK_NEAR(r.col("y"), exact, tests::solver_tol(rtol, atol));
}

TEST_CASE("Pid PI control of 1/(s + 1), Kp = 1, Ki = 2: y = 1 - exp(-t) cos t") {
  // Closed loop (Kp s + Ki)/(s^2 + (1 + Kp) s + Ki) = (s + 2)/(s^2 + 2 s + 2); step response
  // 1 - e^-t cos t (poles -1 +- j).
  const double rtol = 1e-10, atol = 1e-12;
  const Run r = run(R"(t_end="8" output_step="0.01" )" + kTight, pid_loop(R"(kp="1" ki="2")", 1.0));
  REQUIRE(r.result.completed);
  const Eigen::ArrayXd t = r.col("t").array();
  const Eigen::VectorXd exact = 1 - (-t).exp() * t.cos();
  CHECK_NEAR(r.col("y"), exact, tests::solver_tol(rtol, atol));
}

TEST_CASE("Pid saturated P control: the solver locates the switch out of saturation") {
  // Kp = 4, u <= 2 on 1/(s + 1), r = 1: v = 4 (1 - y) > 2 first, so y = 2 (1 - e^-t) until
  // y = 0.5 at t1 = ln(4/3); then linear, y' = 4 - 5 y: y = 0.8 - 0.3 e^(-5 (t - t1)).
  const double rtol = 1e-10, atol = 1e-12, t1 = std::log(4.0 / 3.0);
  const Run r =
      run(R"(t_end="2" output_step="0.01" )" + kTight, pid_loop(R"(kp="4" upper="2")", 1.0));
  REQUIRE(r.result.completed);
  CHECK(r.result.stats.zero_crossing_events >= 1);
  const Eigen::ArrayXd t = r.col("t").array();
  const Eigen::ArrayXd sat = 2 * (1 - (-t).exp());
  const Eigen::ArrayXd lin = 0.8 - 0.3 * (-5 * (t - t1)).exp();
  const Eigen::VectorXd exact = (t < t1).select(sat, lin);
  // A switch missed by one solver step would leave an error of order the step (~1e-3). With
  // the located crossing the error is the solver's plus that of the restart at the event
  // (measured 9e-10 at t = 0.57, just over solver_tol): allow 10x solver_tol, still six
  // decades below a missed switch.
  CHECK_NEAR(r.col("y"), exact, tests::solver_tol(10 * rtol, 10 * atol));
  const Eigen::ArrayXd u = r.col("u").array();
  CHECK_NEAR(Eigen::VectorXd((t < t1).select(u, 2.0)), Eigen::VectorXd::Constant(t.size(), 2.0),
             tests::kExact);
}

TEST_CASE("Pid filtered derivative: ramp -> Kd a (1 - exp(-N t)), step -> Kd N exp(-N t)") {
  const double kd = 0.5, n = 10, a = 3, rtol = 1e-10, atol = 1e-12;
  const Run r = run(R"(t_end="1" output_step="0.01" )" + kTight,
                    R"(<block id="ramp" type="Ramp" slope="3" start_time="0"/>
                       <block id="step" type="Step" time="0"/>
                       <block id="d1" type="Pid" kd="0.5" n="10"/>
                       <block id="d2" type="Pid" kd="0.5" n="10"/>
                       <connect from="ramp.out" to="d1.e"/>
                       <connect from="step.out" to="d2.e"/>
                       <log signal="d1.u" name="ramp"/>
                       <log signal="d2.u" name="step"/>)");
  REQUIRE(r.result.completed);
  const Eigen::ArrayXd t = r.col("t").array();
  const Eigen::VectorXd ramp = kd * a * (1 - (-n * t).exp());
  const Eigen::VectorXd step = kd * n * (-n * t).exp();  // D(s) = Kd N s/(s + N) on 1/s
  CHECK_NEAR(r.col("ramp"), ramp, tests::solver_tol(rtol, atol));
  // The step output u = N (Kd - F) is a cancelling difference: the filter state F (~Kd) is
  // trusted to solver_tol, so u to N times that on the scale Kd (measured 3.5e-9 at t = 0.45).
  CHECK_NEAR(r.col("step"), step, (tests::Tol{n * 10 * (atol + rtol * kd), 0.0}));
}

TEST_CASE("Pid clamping anti-windup: integrator bounded, output leaves saturation at once") {
  // PI (Kp = 1, Ki = 2) on 1/(s + 1) with u in [-0.5, 0.5]: r = 1 is unreachable (needs
  // u = 1), so e >= 0.5 while r = 1 and a plain integrator winds up (I' = 2 e >= 1); at
  // t = 5 r drops to 0.2 (reachable).
  const std::string loop = R"(<block id="r" type="Step" time="5" before="1" after="0.2"/>
    <block id="sum" type="Sum" signs="+-"/>
    <block id="plant" type="TransferFcn" num="[1]" den="[1 1]"/>
    <connect from="r.out" to="sum.in1"/>
    <connect from="plant.out" to="sum.in2"/>
    <connect from="sum.out" to="pid.e"/>
    <connect from="pid.u" to="plant.in"/>
    <log signal="pid.u" name="u"/>
    <log signal="plant.out" name="y"/>)";
  const std::string clamp =
      R"(<block id="pid" type="Pid" kp="1" ki="2" lower="-0.5" upper="0.5"/>)";
  const std::string none =
      R"(<block id="pid" type="Pid" kp="1" ki="2" lower="-0.5" upper="0.5" anti_windup="none"/>)";
  // Integrator at t = 4.9 (just before the set-point change).
  const Run c49 = run(R"(t_end="4.9" output_step="0.01" )" + kTight, clamp + loop);
  const Run n49 = run(R"(t_end="4.9" output_step="0.01" )" + kTight, none + loop);
  REQUIRE(c49.result.completed);
  REQUIRE(n49.result.completed);
  const double I_clamp = c49.state("pid.integral"), I_none = n49.state("pid.integral");
  MESSAGE("I(4.9): clamping " << I_clamp << ", none " << I_none);
  // Clamping: saturated from t = 0 with Ki e > 0, so I never moves from 0. Without: I grows
  // like 2 int e dt >= t; exactly 2 (0.5 t + 0.5 (1 - e^-t)) = 5.898 at t = 4.9.
  CHECK(std::abs(I_clamp) < 1e-9);
  CHECK(I_none == doctest::Approx(2 * (0.5 * 4.9 + 0.5 * (1 - std::exp(-4.9)))).epsilon(1e-6));
  // Time after the set-point change until the output leaves the upper limit.
  const Run c = run(R"(t_end="15" output_step="0.01" )" + kTight, clamp + loop);
  const Run w = run(R"(t_end="15" output_step="0.01" )" + kTight, none + loop);
  REQUIRE(c.result.completed);
  REQUIRE(w.result.completed);
  auto leave_time = [](const Run& run) {
    const Eigen::VectorXd t = run.col("t"), u = run.col("u");
    for (Eigen::Index k = 0; k < t.size(); ++k)
      if (t[k] >= 5.0 && u[k] < 0.5 - 1e-9)
        return t[k];
    return 1e9;
  };
  const double tc = leave_time(c), tw = leave_time(w);
  MESSAGE("leaves saturation at t = " << tc << " (clamping), " << tw << " (none)");
  // Clamping: v = e + I = (0.2 - 0.5) + 0 < 0.5 right after the step: the first row after 5.
  CHECK(tc <= 5.01);
  // Windup: I ~ 5.9 must first unwind at I' = 2 e with |e| <= 0.3: several seconds.
  CHECK(tw > 8.0);
  // Clamping reaches the set point (PI, no steady-state error); the wound-up loop is still
  // recovering from its overshoot at the same time.
  const Eigen::VectorXd yc = c.col("y");
  CHECK(std::abs(yc[yc.size() - 1] - 0.2) < 1e-3);
}

TEST_CASE("Pid discrete (forward Euler) converges to the continuous PI loop at order 1") {
  // Same PI loop as above (exact 1 - e^-t cos t); the discrete PID's output is held between
  // samples, an O(T) error. Compare the maximal error over [0, 3] for T = 1e-2, 1e-3, 1e-4.
  std::vector<double> err;
  for (const char* T : {"0.01", "0.001", "0.0001"}) {
    const Run r = run(R"(t_end="3" output_step="0.01" )" + kTight,
                      pid_loop(std::string(R"(kp="1" ki="2" period=")") + T + "\"", 1.0));
    REQUIRE(r.result.completed);
    const Eigen::ArrayXd t = r.col("t").array();
    const Eigen::ArrayXd exact = 1 - (-t).exp() * t.cos();
    err.push_back((r.col("y").array() - exact).abs().maxCoeff());
  }
  const double slope1 = std::log10(err[0] / err[1]), slope2 = std::log10(err[1] / err[2]);
  MESSAGE("max error " << err[0] << ", " << err[1] << ", " << err[2] << "; decades per decade "
                       << slope1 << ", " << slope2);
  // First order: one decade of error per decade of T; [0.8, 1.2] allows the leading term's
  // higher-order corrections (the CVODE error, ~1e-11, is far below the 1e-4 smallest error).
  CHECK(slope1 > 0.8);
  CHECK(slope1 < 1.2);
  CHECK(slope2 > 0.8);
  CHECK(slope2 < 1.2);
}

// ---- WrapAngle --------------------------------------------------------------------------------

TEST_CASE("WrapAngle: wrap(x) in (-pi, pi), pi included, SPEC 0.3 - element-wise, feeds through") {
  CHECK(blocks::wrap_angle(0.0) == 0.0);
  CHECK(blocks::wrap_angle(kPi) == kPi);
  CHECK(blocks::wrap_angle(-kPi) == kPi);  // the closed end of (-pi, pi]
  CHECK(blocks::wrap_angle(3 * kPi) == doctest::Approx(kPi).epsilon(1e-15));
  CHECK(blocks::wrap_angle(-3 * kPi) == doctest::Approx(kPi).epsilon(1e-15));
  CHECK(blocks::wrap_angle(2 * kPi) == 0.0);
  CHECK(blocks::wrap_angle(7.0) == doctest::Approx(7.0 - 2 * kPi).epsilon(1e-15));
  CHECK(blocks::wrap_angle(-4.0) == doctest::Approx(-4.0 + 2 * kPi).epsilon(1e-15));
  CHECK(blocks::wrap_angle(kPi + 1e-9) == doctest::Approx(-kPi + 1e-9).epsilon(1e-15));
  // Property: the result lies in (-pi, pi] and differs from x by a multiple of 2 pi.
  for (double x = -50.0; x <= 50.0; x += 0.37) {
    const double w = blocks::wrap_angle(x);
    CHECK(w > -kPi);
    CHECK(w <= kPi);
    const double turns = (x - w) / (2 * kPi);
    CHECK(std::abs(turns - std::round(turns)) < 1e-12);
  }
  auto b = tests::make_block("WrapAngle", {});
  tests::BlockHarness h(*b);
  CHECK(h.feeds_through("in", "out"));
  h.set("in", {1.0, 4.0, -kPi});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({1.0, 4.0 - 2 * kPi, kPi}), tests::kRoundoff);
}

// ---- FirstOrder -------------------------------------------------------------------------------

TEST_CASE("FirstOrder continuous: y' = (u - y)/tau, no feedthrough - step response exact") {
  blocks::FirstOrder block("f", 0.02, tests::vec({0.5}), 0.0, 0.0, false);
  tests::BlockHarness h(block);
  CHECK_FALSE(h.feeds_through("in", "out"));
  h.set("in", {1.0, 2.0});
  CHECK_NEAR(h.eval("out"), tests::vec({0.5, 0.5}), tests::kExact);
  CHECK_NEAR(h.derivatives(), tests::vec({25.0, 75.0}), tests::kRoundoff);
  const double tau = 0.02, rtol = 1e-10, atol = 1e-12;
  const Run r = run(R"(t_end="0.2" output_step="0.001" )" + kTight,
                    R"(<block id="s" type="Step" time="0"/>
                       <block id="f" type="FirstOrder" tau="0.02"/>
                       <connect from="s.out" to="f.in"/>
                       <log signal="f.out" name="y"/>)");
  REQUIRE(r.result.completed);
  const Eigen::ArrayXd t = r.col("t").array();
  CHECK_NEAR(r.col("y"), Eigen::VectorXd(1 - (-t / tau).exp()), tests::solver_tol(rtol, atol));
}

TEST_CASE("FirstOrder discrete: exact at the samples for a held input, P-6 (20 ms, 1 ms)") {
  auto b = tests::make_block("FirstOrder", {{"tau", "0.02"}, {"period", "0.001"}});
  CHECK(b->sample_time().is_discrete());
  tests::BlockHarness h(*b);
  h.set("in", 1.0);
  CHECK(h.eval_scalar("out") == 0.0);
  CHECK_NEAR(h.update_discrete(), tests::vec({1 - std::exp(-0.05)}), tests::kRoundoff);
  const Run r = run(R"(t_end="0.2" output_step="0.001" )" + kTight,
                    R"(<block id="s" type="Step" time="0"/>
                       <block id="f" type="FirstOrder" tau="0.02" period="0.001"/>
                       <connect from="s.out" to="f.in"/>
                       <log signal="f.out" name="y"/>)");
  REQUIRE(r.result.completed);
  const Eigen::ArrayXd t = r.col("t").array();
  // y[k] = 1 - e^(-k T/tau): the recursion's rounding over 200 samples stays ~1e-14.
  CHECK_NEAR(r.col("y"), Eigen::VectorXd(1 - (-t / 0.02).exp()), tests::kRoundoff);
}

TEST_CASE("FirstOrder: rejected parameters") {
  using doctest::Contains;
  CHECK_THROWS_WITH_AS(tests::make_block("FirstOrder", {{"tau", "0"}}), Contains("tau > 0 s, got 0"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("FirstOrder", {}), Contains("tau"), engine::ParameterError);
  try {
    blocks::FirstOrder f("f", 1.0, tests::vec({0.0, std::nan("")}), 0.0, 0.0, false);
    FAIL("expected a ParameterError");
  } catch (const engine::ParameterError& e) {
    CHECK(e.parameter() == "y0");
    CHECK(std::string(e.what()) == "expected finite entries, got nan at element 2");
  }
  CHECK_THROWS_WITH_AS(tests::make_block("FirstOrder", {{"tau", "1"}, {"period", "-1"}}), Contains("got -1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("FirstOrder", {{"tau", "1"}, {"period", "0.1"}, {"offset", "0.1"}}),
                       Contains("0 <= offset < period"), engine::ParameterError);
}

// ---- BackwardDifference -----------------------------------------------------------------------

TEST_CASE("BackwardDifference: (u[k] - u[k-1]) / T, first output 0 - exact on a ramp") {
  auto b = tests::make_block("BackwardDifference", {{"period", "0.01"}});
  tests::BlockHarness h(*b);
  CHECK(h.feeds_through("in", "out"));
  h.set("in", {1.0, 2.0});
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, 0.0}), tests::kExact);  // no previous sample yet
  h.update_discrete();
  h.set("in", {1.5, 1.0});
  CHECK_NEAR(h.eval("out"), tests::vec({50.0, -100.0}), tests::kRoundoff);
  const Run r = run(R"(t_end="1" output_step="0.01" )" + kTight,
                    R"(<block id="ramp" type="Ramp" slope="3" start_time="0"/>
                       <block id="d" type="BackwardDifference" period="0.01"/>
                       <connect from="ramp.out" to="d.in"/>
                       <log signal="d.out" name="y"/>)");
  REQUIRE(r.result.completed);
  Eigen::VectorXd expected = Eigen::VectorXd::Constant(r.col("y").size(), 3.0);
  expected[0] = 0.0;
  // The sample times are exact tick multiples; differencing 3 t_k loses ~1e-16 / 0.01.
  CHECK_NEAR(r.col("y"), expected, tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("BackwardDifference", {{"period", "0"}}),
                       doctest::Contains("period > 0"), engine::ParameterError);
}

// ---- Datasheets -------------------------------------------------------------------------------

// The datasheets themselves (ports, examples, equation references) are checked for every
// registered type by tests/engine/block_docs_test.cpp.
TEST_CASE("control family: the control category has exactly these types") {
  Strings control;
  for (const std::string& type : registry().types())
    if (registry().find(type)->doc.category == "control")
      control.push_back(type);
  CHECK(control == Strings{"BackwardDifference", "FirstOrder", "Pid", "WrapAngle"});
}

TEST_CASE("FirstOrder y0=\"input\": starts at its input during the first major step, then filters") {
  for (const char* period : {"0", "0.01"}) {
    CAPTURE(period);
    engine::Registry r;
    blocks::register_all(r);
    const engine::ExpressionScope scope;
    engine::Attributes a("f", "FirstOrder", {{"tau", "0.1"}, {"y0", "input"}, {"period", period}},
                         scope);
    const auto b = engine::create_block(r, "FirstOrder", "f", a);
    tests::BlockHarness h(*b);
    h.set("in", 1.5).set_sample_hit(true);
    h.settle();
    CHECK(h.eval_scalar("out") == 1.5);  // exact: the state is set to the input
    h.set("in", 2.5);                    // the input still settles within t0: followed
    h.settle();
    CHECK(h.eval_scalar("out") == 2.5);
    h.set_time(0.01).set("in", 3.5);  // a later step: no reload, the filter acts
    h.settle();
    CHECK(h.eval_scalar("out") == 2.5);
  }
}

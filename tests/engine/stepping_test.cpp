// The stepping contract (docs/stepping.md) checked row by row against closed forms, on
// diagrams without continuous states under every solver (with and without max_step, sampled
// and unsampled blocks), on a Saturation fed back through a UnitDelay under the fixed-step
// solvers.
//
// Tolerances: the blocks here compute lo, hi, u, a sign test or a held sample; each logged
// value is therefore an exact function of other logged values or of std::sin at the row's
// time, and the rows are compared exactly (tolerance 0), except the Sine column itself, whose
// closed form is compared within one rounding (1e-15 absolute; |sin| <= 1).

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/run_diagram.h"

namespace {

struct Config {
  const char* solver;
  std::optional<double> max_step;  // CVODE only
  std::optional<double> step;      // rk4, euler only
  /// The longest step the contract allows: min(output_step, max_step or step).
  double bound(double output_step) const {
    double b = output_step;
    if (max_step && *max_step > 0.0) b = std::min(b, *max_step);
    if (step) b = std::min(b, *step);
    return b;
  }
};

// CVODE with and without max_step, rk4 and euler with a step finer and one coarser than
// output_step.
const std::vector<Config>& configs() {
  static const std::vector<Config> c = {
      {"cvode-bdf", std::nullopt, std::nullopt}, {"cvode-bdf", 0.1, std::nullopt},
      {"cvode-adams", std::nullopt, std::nullopt}, {"cvode-adams", 0.3, std::nullopt},
      {"rk4", std::nullopt, 0.05},                 {"rk4", std::nullopt, 1.0},
      {"euler", std::nullopt, 0.01},               {"euler", std::nullopt, 0.25},
  };
  return c;
}

engine::SimSettings overrides(const Config& c) {
  engine::SimSettings o;
  o.solver = c.solver;
  if (c.step) {
    o.step = *c.step;
  } else {
    o.rtol = 1e-6;
    o.atol = 1e-8;
    o.max_step = c.max_step.value_or(0.0);  // 0: unlimited, also over a diagram's max_step
  }
  return o;
}

std::string label(const Config& c) {
  std::string s = c.solver;
  if (c.max_step) s += " max_step=" + std::to_string(*c.max_step);
  if (c.step) s += " step=" + std::to_string(*c.step);
  return s;
}

// t_end 10, output_step 0.5; the <diagram>'s own solver settings are overridden per Config.
std::string stateless(const std::string& body) {
  return R"(<diagram name="stateless" t_end="10" output_step="0.5" solver="cvode-bdf"
                     rtol="1e-6" atol="1e-8">
              <block id="sine" type="Sine" amplitude="1" frequency="1"/>)" +
         body + "</diagram>";
}

void check_sine_column(const tests::Run& run) {
  const Eigen::VectorXd t = run.col("t"), u = run.col("u");
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    CAPTURE(t[k]);
    CHECK(std::abs(u[k] - std::sin(t[k])) <= 1e-15);
  }
}

void check_grid(const tests::Run& run, const Config& c) {
  REQUIRE(run.result.completed);
  const Eigen::VectorXd t = run.col("t");
  REQUIRE(t.size() == 21);
  for (Eigen::Index k = 0; k < t.size(); ++k) CHECK(t[k] == 0.5 * static_cast<double>(k));
  // A major step at least every bound: t_end / bound steps (the solver's count, which the
  // located crossings only raise).
  CHECK(run.result.stats.solver.steps >= std::lround(10.0 / c.bound(0.5)));
  CHECK(run.result.stats.major_steps > run.result.stats.solver.steps);  // t0, then each step
}

}  // namespace

TEST_CASE("a diagram without states switches a Switch wherever its sine control changes sign") {
  // Sine (rad/s, see `blocksim blocks Sine`) into the control of a Switch between 1 and -1:
  // y = 1 where sin t >= 0, else -1; negative on (pi, 2pi) and (3pi, 10], i.e. the rows
  // 3.5 .. 6.0 and 9.5, 10.
  for (const Config& c : configs()) {
    CAPTURE(label(c));
    // The diagram's own settings are CVODE with max_step 0.1; each Config replaces them.
    const auto run = tests::run_file("tests/data/stepping/sine_switch.xml", overrides(c));
    check_grid(run, c);
    CHECK(run.result.integrator == "none (no continuous states)");
    check_sine_column(run);
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    int negative = 0;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      CHECK(y[k] == (std::sin(t[k]) >= 0.0 ? 1.0 : -1.0));
      negative += y[k] < 0.0;
    }
    CHECK(negative == 8);  // 3.5, 4, 4.5, 5, 5.5, 6, 9.5, 10
  }
}

TEST_CASE("a diagram without states saturates, takes maxima and flags crossings row by row") {
  // sat = clamp(sin t, -0.5, 0.5); mx = max(sin t, sin(t + 1)) (a second Sine with phase 1);
  // hit = 1 exactly at the ramp's crossing of 2.5 (an output time), else 0.
  const std::string body = R"(
      <block id="sat" type="Saturation" lower="-0.5" upper="0.5"/>
      <block id="shifted" type="Sine" amplitude="1" frequency="1" phase="1"/>
      <block id="mx" type="MinMax" function="max" inputs="2"/>
      <block id="ramp" type="Ramp" slope="1"/>
      <block id="hit" type="HitCrossing" level="2.5" direction="rising"/>
      <connect from="sine.out" to="sat.in"/>
      <connect from="sine.out" to="mx.in1"/>
      <connect from="shifted.out" to="mx.in2"/>
      <connect from="ramp.out" to="hit.in"/>
      <log signal="sine.out" name="u"/>
      <log signal="shifted.out" name="v"/>
      <log signal="sat.out" name="sat"/>
      <log signal="mx.out" name="mx"/>
      <log signal="hit.out" name="hit"/>)";
  for (const Config& c : configs()) {
    CAPTURE(label(c));
    const auto run = tests::run_text(stateless(body), overrides(c));
    check_grid(run, c);
    check_sine_column(run);
    const Eigen::VectorXd t = run.col("t"), u = run.col("u"), v = run.col("v");
    const Eigen::VectorXd sat = run.col("sat"), mx = run.col("mx"), hit = run.col("hit");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      CHECK(std::abs(v[k] - std::sin(t[k] + 1.0)) <= 1e-15);
      CHECK(sat[k] == std::clamp(u[k], -0.5, 0.5));
      CHECK(mx[k] == std::max(u[k], v[k]));
      CHECK(hit[k] == (t[k] == 2.5 ? 1.0 : 0.0));
    }
  }
}

TEST_CASE("a diagram without states with slow sampled blocks still steps to every output time") {
  // A ZeroOrderHold and a UnitDelay of period 5: hits at 0, 5, 10 only. The sine crosses zero
  // twice between the hits at 5 and 10, which the steps between those hits must see.
  //   held(t) = sin(5 floor(t/5)),  delayed(t) = sin(5 (floor(t/5) - 1)) (0 before t = 5),
  //   y = 1 where sin t >= 0, else held(t).
  const std::string body = R"(
      <block id="plus" type="Constant" value="1"/>
      <block id="zoh" type="ZeroOrderHold" period="5"/>
      <block id="delay" type="UnitDelay" period="5"/>
      <block id="sw" type="Switch" threshold="0"/>
      <connect from="sine.out" to="zoh.in"/>
      <connect from="sine.out" to="delay.in"/>
      <connect from="plus.out" to="sw.in1"/>
      <connect from="sine.out" to="sw.in2"/>
      <connect from="zoh.out" to="sw.in3"/>
      <log signal="sine.out" name="u"/>
      <log signal="zoh.out" name="held"/>
      <log signal="delay.out" name="delayed"/>
      <log signal="sw.out" name="y"/>)";
  for (const Config& c : configs()) {
    CAPTURE(label(c));
    const auto run = tests::run_text(stateless(body), overrides(c));
    check_grid(run, c);
    check_sine_column(run);
    const Eigen::VectorXd t = run.col("t"), held = run.col("held"), delayed = run.col("delayed");
    const Eigen::VectorXd y = run.col("y");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      const double n = std::floor(t[k] / 5.0);
      CHECK(held[k] == std::sin(5.0 * n));
      CHECK(delayed[k] == (n >= 1.0 ? std::sin(5.0 * (n - 1.0)) : 0.0));
      CHECK(y[k] == (std::sin(t[k]) >= 0.0 ? 1.0 : held[k]));
    }
  }
}

TEST_CASE("a Saturation fed back through a UnitDelay outputs clamp of its input at every row") {
  // u = 1.5 sin t - 0.5 delay(sat), sat = Saturation(u, -0.8, 0.8), x = integral of sat (a
  // continuous state). Every logged sat must be clamp(logged u), exactly: the cases below put
  // a limit crossing in a step that ends at a hit of the delay (the hit moves u back inside)
  // and output times inside the fixed solver's steps.
  const std::string xml = R"(
    <diagram name="loop" t_end="20" output_step="0.05" solver="rk4" step="0.01">
      <param name="T" value="0.1"/>
      <block id="s" type="Sine" amplitude="1.5" frequency="1"/>
      <block id="sum" type="Sum" signs="+-"/>
      <block id="sat" type="Saturation" lower="-0.8" upper="0.8"/>
      <block id="d" type="UnitDelay" period="T"/>
      <block id="g" type="Gain" k="0.5"/>
      <block id="i" type="Integrator"/>
      <connect from="s.out" to="sum.in1"/>
      <connect from="g.out" to="sum.in2"/>
      <connect from="sum.out" to="sat.in"/>
      <connect from="sat.out" to="d.in"/>
      <connect from="d.out" to="g.in"/>
      <connect from="sat.out" to="i.in"/>
      <log signal="sum.out" name="u"/>
      <log signal="sat.out" name="y"/>
      <log signal="i.out" name="x"/>
    </diagram>)";
  struct Case {
    const char* solver;
    double step;  // 0: CVODE
    const char* period;
    std::optional<double> max_step;
  };
  const Case cases[] = {
      {"rk4", 0.01, "0.025", {}},  {"euler", 0.01, "0.025", {}}, {"rk4", 0.035, "0.1", {}},
      {"rk4", 0.035, "0.07", {}},  {"euler", 0.02, "0.07", {}},  {"rk4", 0.005, "0.025", {}},
      {"cvode-bdf", 0, "0.1", {}}, {"cvode-adams", 0, "0.07", 0.05},
  };
  for (const Case& c : cases) {
    const std::string what = std::string(c.solver) + " step " + std::to_string(c.step) +
                             " period " + c.period;
    CAPTURE(what);
    engine::SimSettings o;
    o.solver = c.solver;
    if (c.step > 0) {
      o.step = c.step;
    } else {
      o.rtol = 1e-8;
      o.atol = 1e-10;
      o.max_step = c.max_step;
    }
    const auto run = tests::run_text(xml, o, {{"T", c.period}});
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), u = run.col("u"), y = run.col("y");
    REQUIRE(t.size() == 401);
    int at_limit = 0;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      CAPTURE(t[k]);
      CHECK(y[k] == std::clamp(u[k], -0.8, 0.8));
      at_limit += std::abs(y[k]) == 0.8;
    }
    CHECK(at_limit > 50);  // the limits are reached, repeatedly
  }
}

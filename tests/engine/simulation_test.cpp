// Whole-diagram runs against analytic solutions: the engine's semantics (evaluation order,
// CVODE dense output at output times, events, sample hits) end to end.

#include <doctest/doctest.h>

#include <cmath>

#include "engine/loading/expression.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string diagram(const std::string& attrs, const std::string& body) {
  return "<diagram name=\"t\" " + attrs + ">\n" + body + "</diagram>\n";
}

}  // namespace

TEST_CASE("exponential decay x' = -k x matches exp(-k t) within the solver tolerance") {
  const double k = 0.7, rtol = 1e-8, atol = 1e-10;
  for (const char* solver : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(solver);
    const auto run = tests::run_text(diagram(
        "t_end=\"10\" output_step=\"0.05\" solver=\"" + std::string(solver) +
            "\" rtol=\"1e-8\" atol=\"1e-10\"",
        R"(<param name="k" value="0.7"/>
           <block id="x" type="Integrator" x0="1"/>
           <block id="g" type="Gain" k="-k"/>
           <connect from="x.out" to="g.in"/>
           <connect from="g.out" to="x.in"/>
           <log signal="x.out" name="x"/>)"));
    REQUIRE(run.result.completed);
    const Eigen::VectorXd t = run.col("t"), x = run.col("x");
    REQUIRE(t.size() == 201);
    CHECK(t[200] == 10.0);
    const Eigen::VectorXd exact = (-k * t.array()).exp();
    // The global error of a stable decay stays within a small multiple of the local
    // tolerance; 10x (solver_tol) is the documented margin.
    CHECK_NEAR(x, exact, tests::solver_tol(rtol, atol));
  }
}

TEST_CASE("harmonic oscillator keeps phase and energy over 100 periods") {
  // x'' = -w^2 x, x(0) = 1, x'(0) = 0: x = cos(w t), energy (x'^2/w^2 + x^2)/2 = 1/2.
  const double w = 2.0, periods = 100.0, t_end = periods * 2 * kPi / w;
  const auto run = tests::run_text(diagram(
      "t_end=\"" + engine::format_value(Eigen::MatrixXd::Constant(1, 1, t_end)) +
          "\" output_step=\"0.5\" solver=\"cvode-adams\" rtol=\"1e-10\" atol=\"1e-12\"",
      R"(<param name="w" value="2"/>
         <block id="x" type="Integrator" x0="1"/>
         <block id="v" type="Integrator" x0="0"/>
         <block id="g" type="Gain" k="-w^2"/>
         <connect from="v.out" to="x.in"/>
         <connect from="x.out" to="g.in"/>
         <connect from="g.out" to="v.in"/>
         <log signal="x.out" name="x"/>
         <log signal="v.out" name="v"/>)"));
  REQUIRE(run.result.completed);
  CHECK(run.result.t_reached == t_end);
  const Eigen::VectorXd t = run.col("t"), x = run.col("x"), v = run.col("v");
  // Phase from the final sample, energy at every sample.
  const double xf = x[x.size() - 1], vf = v[v.size() - 1], tf = t[t.size() - 1];
  const double phase_err = std::atan2(-vf / w, xf) - std::remainder(w * tf, 2 * kPi);
  const double phase_err_wrapped = std::remainder(phase_err, 2 * kPi);
  const Eigen::ArrayXd energy = 0.5 * (v.array().square() / (w * w) + x.array().square());
  const double energy_err = (energy - 0.5).abs().maxCoeff();
  MESSAGE("phase error " << phase_err_wrapped << " rad, energy error " << energy_err);
  // Adams at rtol 1e-10 makes a phase error that grows linearly: ~1e-10 rad per radian of
  // w*t gives ~6e-8 rad after 1257 rad; 1e-6 leaves a factor 15. Energy drifts less.
  CHECK(std::abs(phase_err_wrapped) < 1e-6);
  CHECK(energy_err < 1e-6);
}

TEST_CASE("a ramp through an integrator gives the analytic parabola, kink at start_time") {
  // u = slope (t - t0) for t >= t0, else 0; x = slope (t - t0)^2 / 2.
  const auto run = tests::run_text(diagram(
      "t_end=\"4\" output_step=\"0.01\" solver=\"cvode-bdf\" rtol=\"1e-9\" atol=\"1e-11\"",
      R"(<block id="r" type="Ramp" slope="3" start_time="1.5" initial="0"/>
         <block id="x" type="Integrator" x0="0"/>
         <connect from="r.out" to="x.in"/>
         <log signal="r.out" name="u"/>
         <log signal="x.out" name="x"/>)"));
  REQUIRE(run.result.completed);
  const Eigen::ArrayXd t = run.col("t").array();
  const Eigen::ArrayXd tt = (t - 1.5).max(0.0);
  CHECK_NEAR(run.col("u"), Eigen::VectorXd(3.0 * tt), tests::kRoundoff);
  CHECK_NEAR(run.col("x"), Eigen::VectorXd(1.5 * tt.square()), tests::solver_tol(1e-9, 1e-11));
}

TEST_CASE("Van der Pol at rtol 1e-6 agrees with a run at 100x tighter tolerance") {
  const std::string file = "diagrams/demo/van_der_pol.xml";
  engine::SimSettings loose, tight;
  loose.rtol = 1e-6;
  loose.atol = 1e-8;
  tight.rtol = 1e-8;
  tight.atol = 1e-10;
  const auto a = tests::run_file(file, loose), b = tests::run_file(file, tight);
  REQUIRE(a.result.completed);
  REQUIRE(b.result.completed);
  const Eigen::VectorXd xa = a.col("x"), xb = b.col("x");
  REQUIRE(xa.size() == xb.size());
  const double diff = (xa - xb).cwiseAbs().maxCoeff();
  MESSAGE("max |x(rtol 1e-6) - x(rtol 1e-8)| = " << diff);
  // The limit cycle amplifies local errors during its fast phases; the loose run's global
  // error is bounded by ~1e3 x its rtol on [0, 20] (measured ~2e-5); 1e-3 would flag a
  // broken integration (wrong dense output, lost steps) yet tolerate the solver's own error.
  CHECK(diff < 1e-3);
  CHECK(diff > 0.0);  // the two runs are genuinely different integrations
}

TEST_CASE("RK4 agrees with CVODE on a smooth problem within RK4's error bound") {
  // x'' = -x: RK4's global error after T with step h is <= T h^4 / 120 (per-step error of
  // the degree-4 Taylor polynomial of exp(h*lambda), |lambda| = 1, accumulated linearly).
  const std::string body = R"(<block id="x" type="Integrator" x0="1"/>
     <block id="v" type="Integrator" x0="0"/>
     <block id="g" type="Gain" k="-1"/>
     <connect from="v.out" to="x.in"/>
     <connect from="x.out" to="g.in"/>
     <connect from="g.out" to="v.in"/>
     <log signal="x.out" name="x"/>)";
  const double T = 10.0, h = 0.05;
  engine::SimSettings rk4;
  rk4.solver = "rk4";
  rk4.step = h;
  const auto a = tests::run_text(
      diagram("t_end=\"10\" output_step=\"0.1\" solver=\"cvode-adams\" rtol=\"1e-12\" "
              "atol=\"1e-14\"",
              body));
  const auto b = tests::run_text(diagram("t_end=\"10\" output_step=\"0.1\"", body), rk4);
  REQUIRE(a.result.completed);
  REQUIRE(b.result.completed);
  const double bound = T * std::pow(h, 4) / 120.0;
  const double diff = (a.col("x") - b.col("x")).cwiseAbs().maxCoeff();
  MESSAGE("RK4 h = 0.05 vs CVODE: " << diff << " (bound " << bound << ")");
  CHECK(diff <= bound + 1e-10);
  CHECK(diff > bound / 1000);  // RK4's error is real: the two runs are not the same solver
  CHECK(b.result.stats.solver.steps == static_cast<long>(std::llround(T / h)));
}

TEST_CASE("ZeroOrderHold and UnitDelay are exact at sample hits and held in between") {
  // Clock -> ZOH(0.1) -> UnitDelay(0.1): at hit m, zoh = t_m, delay = t_{m-1}.
  const auto run = tests::run_text(diagram(
      "t_end=\"1\" output_step=\"0.025\" solver=\"cvode-bdf\" rtol=\"1e-8\" atol=\"1e-10\"",
      R"(<block id="c" type="Clock"/>
         <block id="z" type="ZeroOrderHold" period="0.1"/>
         <block id="d" type="UnitDelay" period="0.1" x0="-1"/>
         <connect from="c.out" to="z.in"/>
         <connect from="z.out" to="d.in"/>
         <log signal="z.out" name="zoh"/>
         <log signal="d.out" name="delay"/>)"));
  REQUIRE(run.result.completed);
  const Eigen::VectorXd t = run.col("t"), zoh = run.col("zoh"), delay = run.col("delay");
  REQUIRE(t.size() == 41);
  for (int r = 0; r < t.size(); ++r) {
    CAPTURE(t[r]);
    const long m = r / 4;  // 4 output rows per sample period
    const double hit = static_cast<double>(m) / 10.0;
    const double prev = m == 0 ? -1.0 : static_cast<double>(m - 1) / 10.0;
    CHECK(zoh[r] == hit);      // exact: the sampled value of t is the hit time itself
    CHECK(delay[r] == prev);   // exact: one sample late, x0 before the first update
  }
  CHECK(run.result.stats.discrete_hits == 11);  // t = 0, 0.1, ..., 1.0
}

TEST_CASE("two rates in one diagram: each block holds at its own rate") {
  const auto run = tests::run_text(diagram(
      "t_end=\"1.5\" output_step=\"0.01\" solver=\"cvode-bdf\" rtol=\"1e-8\" atol=\"1e-10\"",
      R"(<block id="c" type="Clock"/>
         <block id="fast" type="ZeroOrderHold" period="0.1"/>
         <block id="slow" type="ZeroOrderHold" period="0.25"/>
         <block id="sum" type="Sum" signs="++"/>
         <connect from="c.out" to="fast.in"/>
         <connect from="c.out" to="slow.in"/>
         <connect from="fast.out" to="sum.in1"/>
         <connect from="slow.out" to="sum.in2"/>
         <log signal="fast.out" name="fast"/>
         <log signal="slow.out" name="slow"/>
         <log signal="sum.out" name="sum"/>)"));
  REQUIRE(run.result.completed);
  const Eigen::VectorXd t = run.col("t"), fast = run.col("fast"), slow = run.col("slow");
  for (int r = 0; r < t.size(); ++r) {
    CAPTURE(t[r]);
    const long kf = r / 10, ks = r / 25;  // rows are t = r/100
    CHECK(fast[r] == static_cast<double>(kf) / 10.0);
    CHECK(slow[r] == static_cast<double>(ks) * 25.0 / 100.0);
    CHECK(run.col("sum")[r] == fast[r] + slow[r]);
  }
  // Hits: 16 of the fast rate (0..1.5), 7 of the slow one (0..1.5 by 0.25).
  CHECK(run.result.stats.discrete_hits == 16 + 7);
}

TEST_CASE("bouncing ball: HitCrossing + integrator reset bounce at the analytic times") {
  // h'' = -g, h(0) = h0; at h = 0 falling, v -> -e v. Impacts at t1 = sqrt(2 h0/g), then
  // every 2 e^n v1 / g. Between impacts h is an exact parabola.
  const double g = 9.81, h0 = 1.0, e = 0.8, t_end = 3.0;
  const auto run = tests::run_text(diagram(
      "t_end=\"3\" output_step=\"0.001\" solver=\"cvode-bdf\" rtol=\"1e-10\" atol=\"1e-12\"",
      R"(<param name="g" value="9.81"/>
         <param name="e" value="0.8"/>
         <block id="acc" type="Constant" value="-g"/>
         <block id="v" type="Integrator" x0="0" external_reset="rising" reset_value="port"/>
         <block id="h" type="Integrator" x0="1"/>
         <block id="hit" type="HitCrossing" level="0" direction="falling"/>
         <block id="bounce" type="Gain" k="-e"/>
         <connect from="acc.out" to="v.in"/>
         <connect from="v.out" to="h.in"/>
         <connect from="h.out" to="hit.in"/>
         <connect from="hit.out" to="v.reset"/>
         <connect from="v.out" to="bounce.in"/>
         <connect from="bounce.out" to="v.reset_value"/>
         <log signal="h.out" name="h"/>
         <log signal="v.out" name="v"/>)"));
  REQUIRE(run.result.completed);
  // Analytic impact times and the piecewise parabola.
  std::vector<double> impacts;
  double t_hit = std::sqrt(2 * h0 / g), speed = g * t_hit;
  while (t_hit < t_end) {
    impacts.push_back(t_hit);
    speed *= e;
    t_hit += 2 * speed / g;
  }
  REQUIRE(impacts.size() >= 4);
  auto exact_h = [&](double t) {
    if (t < impacts[0]) return h0 - 0.5 * g * t * t;
    double s = g * impacts[0];
    for (std::size_t i = 0; i < impacts.size(); ++i) {
      s *= e;
      const double next = i + 1 < impacts.size() ? impacts[i + 1] : 1e300;
      if (t < next) {
        const double tau = t - impacts[i];
        return s * tau - 0.5 * g * tau * tau;
      }
    }
    return 0.0;
  };
  const Eigen::VectorXd t = run.col("t"), h = run.col("h");
  Eigen::VectorXd exact(t.size());
  for (int r = 0; r < t.size(); ++r) exact[r] = exact_h(t[r]);
  // A bounce located dt late shifts h by ~|v| dt (|v| <= 4.5 m/s); with CVODE's root
  // tolerance ~1e-14 s and rtol 1e-10 the profile matches to 1e-7 m, which would fail for a
  // bounce off by more than ~2e-8 s (e.g. detected only at the next output time: 1e-3 s).
  constexpr tests::Tol kBounceTol{1e-7, 0.0};
  CHECK_NEAR(h, exact, kBounceTol);
  // One event per impact, plus the upward re-crossings of h = 0 right after each reset.
  CHECK(run.result.stats.zero_crossing_events >= static_cast<long>(impacts.size()));
}

TEST_CASE("external initial condition: an integrator starts from a signal computed at t0") {
  // x(0) = c(0) = cos(0) * 2 = 2 comes from a signal; x' = -x then gives 2 exp(-t).
  const auto run = tests::run_text(diagram(
      "t_end=\"2\" output_step=\"0.1\" solver=\"cvode-bdf\" rtol=\"1e-9\" atol=\"1e-11\"",
      R"(<block id="c" type="Sine" amplitude="2" frequency="1" phase="pi/2"/>
         <block id="x" type="Integrator" x0="port"/>
         <block id="g" type="Gain" k="-1"/>
         <connect from="c.out" to="x.x0"/>
         <connect from="x.out" to="g.in"/>
         <connect from="g.out" to="x.in"/>
         <log signal="x.out" name="x"/>)"));
  REQUIRE(run.result.completed);
  const Eigen::VectorXd t = run.col("t");
  CHECK_NEAR(run.col("x"), Eigen::VectorXd(2.0 * (-t.array()).exp()),
             tests::solver_tol(1e-9, 1e-11));
}

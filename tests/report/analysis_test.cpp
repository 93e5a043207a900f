// The control analyses of the report (report/analysis.h) against closed forms written here:
// the Fig 7.5 loop transfer function by hand and its closed-loop characteristic polynomial, the
// undamped size poles of the printed law (6.5), the roots of the linearized chapter-6 laws; and
// the page section: generated, its numbers those the computation gives.

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "blocksim/blocksim.h"
#include "report/analysis.h"
#include "report/html.h"
#include "report/model.h"

namespace {

namespace fs = std::filesystem;
using cd = std::complex<double>;

const std::string kCobot = std::string(BLOCKSIM_DIAGRAMS_DIR) + "/cobot/";
const std::string kSteering = kCobot + "analysis_7_5_steering_loop.xml";
const std::string kLowpass = kCobot + "analysis_7_5_steering_loop_lowpass.xml";
const std::string kSampled = kCobot + "analysis_7_5_steering_loop_sampled.xml";
const std::string kSteeringExp = kCobot + "exp_7_3_line_steering_loop.xml";
const std::string kLine = kCobot + "analysis_7_3_line_error_dynamics.xml";
const std::string kLineExp = kCobot + "exp_7_3_line.xml";
const std::string kDamping = kCobot + "exp_7_3_line_resize_damping.xml";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("blocksim_analysis_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("report analysis: steering loop: the gains are those of the experiment's parameter table") {
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false);
  // The experiment's own table, read here through the library: every gain the analysis used.
  const blocksim::Model m = blocksim::Model::load(kSteeringExp);
  for (const auto& u : r.used) {
    const engine::ParameterEntry* e = m.parameters().find(u.path);
    REQUIRE(e != nullptr);
    INFO(u.path);
    CHECK(std::stod(e->value) == doctest::Approx(u.value(0, 0)).epsilon(1e-12));
  }
  CHECK(r.gains.kp == m.parameters().find("loop.kp")->number(0, 0));
  CHECK(r.gains.K_ff == m.parameters().find("loop.K_ff")->number(0, 0));
}

TEST_CASE("report analysis: steering loop: linearized L(jw) equals L(s) written by hand to 1e-8") {
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false);
  REQUIRE(r.w.size() > 100);
  // Independent of the report's own comparison: L(s) = C(s) K (s + K_ff) / (s (tau s + 1)) with
  // C(s) = kp + ki/s + kd n s/(s + n), evaluated from the model's frequency response here.
  const report::SteeringGains& g = r.gains;
  const std::vector<double> w = {0.3, 2.0, 17.0, 150.0, 999.0};
  const auto resp = engine::lti::freqresp(r.L.A, r.L.B, r.L.C, r.L.D, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const cd s(0.0, w[k]);
    const cd C = g.kp + g.ki / s + g.kd * g.n * s / (s + g.n);
    const cd L = C * g.K * (s + g.K_ff) / (s * (g.tau * s + 1.0));
    INFO("w = " << w[k] << ", L_lin = " << resp[k](0, 0) << ", L_hand = " << L);
    // 1e-8 relative: the brief's bound; the diagram is linear there, so central differences
    // are exact up to rounding (~1e-11 relative at the step cbrt(eps)).
    CHECK(std::abs(resp[k](0, 0) - L) <= 1e-8 * std::abs(L));
  }
  CHECK(r.max_rel_diff <= 1e-8);
}

TEST_CASE("report analysis: steering loop: closed-loop poles are the roots of tau s^2 + (1 + K kp) s + K kp K_ff") {
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false);
  const report::SteeringGains& g = r.gains;
  REQUIRE(g.ki == 0.0);  // the experiments' PID: proportional only, so the closed loop is second order
  REQUIRE(g.kd == 0.0);
  // 1 + L = 0  <=>  s (tau s + 1) + K kp (s + K_ff) = 0
  const double a = g.tau, b = 1.0 + g.K * g.kp, c = g.K * g.kp * g.K_ff;
  const cd d = std::sqrt(cd(b * b - 4 * a * c, 0.0));
  const cd r1 = (-b - d) / (2 * a), r2 = (-b + d) / (2 * a);
  int reached = 0;
  for (const auto& p : r.poles) {
    if (!p.reached) {
      // the PID's integrator with ki = 0: a mode the command does not reach, at 0
      CHECK(std::abs(p.pole.value) <= 1e-9);
      CHECK(p.state == "loop.pid.integral");
      continue;
    }
    ++reached;
    const double dist = std::min(std::abs(p.pole.value - r1), std::abs(p.pole.value - r2));
    INFO("pole " << p.pole.value << " roots " << r1 << ", " << r2);
    CHECK(dist <= 1e-8 * std::abs(p.pole.value));  // linear diagram: rounding of the differences
  }
  CHECK(reached == 2);
  // Margins: with ki = kd = 0 the phase of L stays in (-180, -90]: no phase crossover.
  CHECK(std::isinf(r.margins.gain_margin));
  // Phase margin by hand: |L(j wc)| = 1, PM = 180 + arg L(j wc) = 90 + atan(wc/K_ff) - atan(wc tau).
  const double wc = r.margins.gain_crossover;
  CHECK(std::abs(std::abs(report::steering_loop_hand(g, wc)) - 1.0) <= 1e-9);
  const double pm = 90.0 + (std::atan(wc / g.K_ff) - std::atan(wc * g.tau)) * 180.0 / std::numbers::pi;
  CHECK(r.margins.phase_margin == doctest::Approx(pm).epsilon(1e-9));
}

TEST_CASE("report analysis: steering loop: the limiter is not reached at the operating point nor during the experiment") {
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, true);
  CHECK(r.op_command == 0.0);
  CHECK(r.run_max_command > 0.0);            // the loop works during the run
  CHECK(r.run_max_command < r.gains.limit);  // and never saturates
  CHECK(r.run_step == doctest::Approx(0.001));
  CHECK(r.pass());
}

TEST_CASE("report analysis: line error dynamics: linearized poles are the analytic roots, within Bauer-Fike") {
  const report::ErrorDynamicsResult r =
      report::analyse_error_dynamics(kLine, kLineExp, kDamping, {0.5, 4.0, 40.0});
  REQUIRE(r.printed.size() == 4);  // 0.5, 4, the experiment's 10, 40
  REQUIRE(r.damped.size() == 4);
  CHECK(r.gains.G3 == 10.0);
  CHECK(r.gains.U == doctest::Approx(0.1));
  CHECK(r.damped_G4 == doctest::Approx(2 * std::sqrt(10.0)));
  for (const auto* sweep : {&r.printed, &r.damped})
    for (const auto& p : *sweep) {
      INFO("G3 = " << p.G3 << " max diff " << p.max_diff << " tol " << p.tol);
      REQUIRE(p.numeric.size() == 7);
      CHECK(p.max_diff <= p.tol);
      if (p.cond > 1e6) continue;  // a double root (G3 = G4^2/4): Bauer-Fike says little there
      // A tolerance that can fail: well below the smallest nonzero pole (a factor 2 on G3 moves
      // the size poles by 40 %).
      double smallest = 1e300;
      for (const cd& z : p.analytic)
        if (z != 0.0) smallest = std::min(smallest, std::abs(z));
      CHECK(p.tol < 0.05 * smallest);
    }
  // The printed law (6.5): the size poles are +-j U sqrt(G3)/L, written here (SPEC 2.12).
  for (const auto& p : r.printed) {
    const double wn = r.gains.U * std::sqrt(p.G3) / r.gains.L;
    for (const cd want : {cd(0, wn), cd(0, -wn)}) {
      double best = 1e300;
      for (const cd& z : p.numeric) best = std::min(best, std::abs(z - want));
      INFO("G3 = " << p.G3 << " want " << want);
      CHECK(best <= p.tol);
    }
  }
  // The workspace channels (G1 = 50, G2 = 20, L = 1): U times -2.929 and -17.071 (SPEC 2.12).
  const auto& p0 = r.printed.front();
  for (const double mu : {-10.0 + std::sqrt(50.0), -10.0 - std::sqrt(50.0)}) {
    int found = 0;
    for (const cd& z : p0.numeric) found += std::abs(z - cd(r.gains.U * mu, 0)) <= p0.tol ? 1 : 0;
    CHECK(found == 2);  // once for X, once for theta
  }
  CHECK(r.pass());
}

TEST_CASE("report analysis: line error dynamics: line_error_roots against the quadratics solved here") {
  report::LineGains g;
  g.G1 = Eigen::Vector3d(50, 50, 30);
  g.G2 = Eigen::Vector3d(20, 20, 4);
  g.G3 = 10;
  g.G4 = 1;
  g.L = 2;
  g.U = 0.3;
  const auto roots = report::line_error_roots(g);
  REQUIRE(roots.size() == 7);
  // each root makes its polynomial vanish (in time: lambda^2 + U b lambda + U^2 c)
  auto vanishes = [&](double b, double c) {
    int n = 0;
    for (const cd& z : roots)
      n += std::abs(z * z + g.U * b * z + g.U * g.U * c) <= 1e-12 ? 1 : 0;
    return n;
  };
  CHECK(vanishes(20.0 / 2, 50.0 / 4) == 2);
  CHECK(vanishes(4.0 / 2, 30.0 / 4) == 2);
  CHECK(vanishes(1.0 / 2, 10.0 / 4) == 2);
  int zero = 0;
  for (const cd& z : roots) zero += z == 0.0 ? 1 : 0;
  CHECK(zero == 1);
}

TEST_CASE("report analysis: the analysis sections: generated, figures drawn, numbers from the computation") {
  const fs::path out = temp_dir("page");
  report::AnalysisEntry e;
  e.kind = "steering_loop";
  e.id = "analysis_7_5_steering_loop";
  e.title = "steering loop";
  e.after = "fig_7_5";
  e.diagram = kSteering;
  e.experiment = kSteeringExp;
  e.variant = kLowpass;
  e.sampled = kSampled;
  e.where = "test";
  const report::AnalysisSection s = report::build_analysis(e, out.string());
  INFO(s.failure);
  CHECK(s.ok);
  CHECK(s.html.find("id=\"analysis_7_5_steering_loop\"") != std::string::npos);
  CHECK(fs::file_size(out / "analysis" / e.id / (e.id + "_bode.png")) > 1000);
  CHECK(fs::exists(out / "analysis" / e.id / (e.id + "_bode.csv")));
  CHECK(fs::file_size(out / "analysis" / e.id / (e.id + "_bode_sampled.png")) > 1000);
  CHECK(fs::exists(out / "analysis" / e.id / (e.id + "_bode_sampled.csv")));
  // The numbers the page prints are those the analysis computes (formatted as the page does).
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false);
  CHECK(s.html.find(report::num(r.margins.phase_margin) + "°") != std::string::npos);
  CHECK(s.html.find(report::num(r.margins.gain_crossover) + " rad/s") != std::string::npos);
  CHECK(s.html.find(report::num(r.gains.K_ff)) != std::string::npos);
  for (const auto& p : r.poles)
    if (!std::isnan(p.pole.damping)) CHECK(s.html.find(report::num(p.pole.damping)) != std::string::npos);
  // the sampled loop's margins, its poles' |z| and damping, and its phase budget
  const report::SteeringLoopResult d = report::analyse_steering_loop(kSteering, kSteeringExp, false, kLowpass, kSampled);
  REQUIRE(d.has_sampled);
  CHECK(s.html.find(report::num(d.margins_d.phase_margin) + "°") != std::string::npos);
  CHECK(s.html.find(report::num(d.margins_d.gain_crossover) + " rad/s") != std::string::npos);
  CHECK(s.html.find(report::num(20.0 * std::log10(d.margins_d.gain_margin)) + " dB") != std::string::npos);
  for (const auto& p : d.poles_d) {
    CHECK(s.html.find(report::num(std::abs(p.pole.value))) != std::string::npos);
    if (!std::isnan(p.pole.damping)) CHECK(s.html.find(report::num(p.pole.damping)) != std::string::npos);
  }
  CHECK(s.html.find(report::num(d.budget.hold) + "°") != std::string::npos);
  CHECK(s.html.find(report::num(d.margins_f.phase_margin - d.margins_d.phase_margin) + "°") != std::string::npos);

  report::AnalysisEntry l;
  l.kind = "error_dynamics";
  l.id = "analysis_7_3_line_error_dynamics";
  l.title = "line";
  l.after = "fig_7_5";
  l.diagram = kLine;
  l.experiment = kLineExp;
  l.variant = kDamping;
  l.sweep = {1.0, 20.0};
  l.where = "test";
  const report::AnalysisSection t = report::build_analysis(l, out.string());
  INFO(t.failure);
  CHECK(t.ok);
  CHECK(fs::file_size(out / "analysis" / l.id / (l.id + "_locus.png")) > 1000);
  const report::ErrorDynamicsResult q = report::analyse_error_dynamics(kLine, kLineExp, kDamping, {1.0, 20.0});
  for (const auto& p : q.printed) CHECK(t.html.find(report::num(p.tol)) != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("report analysis: the analysis sections: a diagram that does not load is a failed section, not a throw") {
  const fs::path out = temp_dir("bad");
  report::AnalysisEntry e;
  e.kind = "steering_loop";
  e.id = "bad";
  e.title = "bad";
  e.diagram = kCobot + "no_such_file.xml";
  e.experiment = kSteeringExp;
  e.where = "report.json: analyses[0] (bad)";
  const report::AnalysisSection s = report::build_analysis(e, out.string());
  CHECK_FALSE(s.ok);
  CHECK(s.failure.find("report.json: analyses[0] (bad)") == 0);
  CHECK(s.html.find("could not be computed") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("report analysis: report file: the analyses member is read and checked") {
  const fs::path d = temp_dir("model");
  fs::create_directories(d / "docs");
  auto write = [&](const std::string& analyses) {
    std::ofstream(d / "report.json")
        << R"({ "title": "t", "intro": "i", "other_figures": "o",
                "documents": [ { "id": "A", "title": "A", "folder": "docs" } ], "analyses": )"
        << analyses << " }";
    return (d / "report.json").string();
  };
  std::ofstream(d / "docs" / "a.xml") << "<diagram/>";
  const report::Model m = report::load_model(write(
      R"([ { "kind": "error_dynamics", "id": "x", "title": "T", "after": "fig_1",
             "diagram": "docs/a.xml", "experiment": "docs/a.xml", "sweep": [1, 2.5] } ])"));
  REQUIRE(m.analyses.size() == 1);
  CHECK(m.analyses[0].sweep == std::vector<double>{1, 2.5});
  CHECK(m.analyses[0].diagram == (d / "docs" / "a.xml").lexically_normal().string());
  CHECK(m.analyses[0].variant.empty());
  auto error = [&](const std::string& a) {
    try {
      report::load_model(write(a));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error(R"([ { "kind": "bode", "id": "x", "title": "T", "after": "f", "diagram": "docs/a.xml",
                     "experiment": "docs/a.xml" } ])")
            .find("analyses[0] (x): \"kind\": 'bode' is neither steering_loop nor error_dynamics") !=
        std::string::npos);
  CHECK(error(R"([ { "kind": "error_dynamics", "id": "x", "title": "T", "after": "f",
                     "diagram": "docs/a.xml", "experiment": "docs/a.xml" } ])")
            .find("missing \"sweep\"") != std::string::npos);
  CHECK(error(R"([ { "kind": "steering_loop", "id": "x", "title": "T", "after": "f",
                     "diagram": "docs/nope.xml", "experiment": "docs/a.xml" } ])")
            .find("\"diagram\": no file") != std::string::npos);
  CHECK(error(R"([ { "kind": "steering_loop", "id": "x", "title": "T", "after": "f", "colour": 1,
                     "diagram": "docs/a.xml", "experiment": "docs/a.xml" } ])")
            .find("unknown member \"colour\"") != std::string::npos);
  // "sampled": a steering_loop's discrete analysis diagram, resolved; not for error_dynamics
  const report::Model ms = report::load_model(write(
      R"([ { "kind": "steering_loop", "id": "x", "title": "T", "after": "f", "diagram": "docs/a.xml",
             "experiment": "docs/a.xml", "sampled": "docs/a.xml" } ])"));
  REQUIRE(ms.analyses.size() == 1);
  CHECK(ms.analyses[0].sampled == (d / "docs" / "a.xml").lexically_normal().string());
  CHECK(error(R"([ { "kind": "error_dynamics", "id": "x", "title": "T", "after": "f", "diagram": "docs/a.xml",
                     "experiment": "docs/a.xml", "sweep": [1], "sampled": "docs/a.xml" } ])")
            .find("\"sampled\": only a steering_loop analysis has a sampled variant") != std::string::npos);
  CHECK(error(R"([ { "kind": "steering_loop", "id": "x", "title": "T", "after": "f", "diagram": "docs/a.xml",
                     "experiment": "docs/a.xml", "sampled": "docs/no.xml" } ])")
            .find("\"sampled\": no file") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("report analysis: experiment gains: every closed loop of the chapter-7 experiments, as their tables say") {
  const auto rows = report::experiment_gains(kCobot);
  int steering = 0, line = 0;
  for (const auto& x : rows) {
    const blocksim::Model m = blocksim::Model::load(x.experiment);
    INFO(x.experiment << " " << x.instance);
    CHECK(x.G3 == m.parameters().find(x.instance + ".G3")->value);
    CHECK(x.G1 == m.parameters().find(x.instance + ".G1")->value);
    if (fs::path(x.experiment).filename() == "exp_7_3_line.xml") ++line;
    if (x.steering_loop) {
      ++steering;
      // the same margins as the linearized loop of the analysis diagram at those gains
      const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, x.experiment, false);
      CHECK(x.margins.phase_margin == doctest::Approx(r.margins.phase_margin).epsilon(1e-9));
      CHECK(x.margins.gain_crossover == doctest::Approx(r.margins.gain_crossover).epsilon(1e-9));
      CHECK(std::isinf(x.margins.gain_margin) == std::isinf(r.margins.gain_margin));
    }
  }
  CHECK(line == 1);
  CHECK(steering >= 1);  // exp_7_3_line_steering_loop.xml
}

TEST_CASE("report analysis: steering loop with the Fig 7.2 low-pass: L_f = L / (tau_f s + 1) to 1e-8") {
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false, kLowpass);
  REQUIRE(r.has_lowpass);
  const blocksim::Model m = blocksim::Model::load(kSteeringExp);
  CHECK(r.filter_tau == m.parameters().find("loop.filter_tau")->number(0, 0));  // the experiment's P-6 filter
  const report::SteeringGains& g = r.gains;
  const std::vector<double> w = {0.3, 2.0, 17.0, 150.0, 999.0};
  const auto resp = engine::lti::freqresp(r.L_f.A, r.L_f.B, r.L_f.C, r.L_f.D, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const cd s(0.0, w[k]);
    const cd L = (g.kp + g.ki / s + g.kd * g.n * s / (s + g.n)) * g.K * (s + g.K_ff) /
                 (s * (g.tau * s + 1.0) * (r.filter_tau * s + 1.0));
    INFO("w = " << w[k] << ", L_f lin = " << resp[k](0, 0) << ", by hand = " << L);
    CHECK(std::abs(resp[k](0, 0) - L) <= 1e-8 * std::abs(L));  // linear diagram, as above
  }
  CHECK(r.max_rel_diff_f <= 1e-8);
  // Phase margin by hand: PM = 90 + atan(wc/K_ff) - atan(wc tau) - atan(wc tau_f) at |L_f| = 1.
  const double wc = r.margins_f.gain_crossover;
  CHECK(std::abs(std::abs(report::steering_loop_lowpass_hand(g, r.filter_tau, wc)) - 1.0) <= 1e-9);
  const double pm =
      90.0 + (std::atan(wc / g.K_ff) - std::atan(wc * g.tau) - std::atan(wc * r.filter_tau)) * 180.0 / std::numbers::pi;
  CHECK(r.margins_f.phase_margin == doctest::Approx(pm).epsilon(1e-9));
  CHECK(r.margins_f.phase_margin < r.margins.phase_margin);  // the filter costs phase
  // Closed loop: s (tau s + 1)(tau_f s + 1) + K kp (s + K_ff) = 0 (ki = kd = 0), a cubic; each
  // reached pole is a root of it.
  REQUIRE(g.ki == 0.0);
  REQUIRE(g.kd == 0.0);
  int reached = 0;
  for (const auto& p : r.poles_f) {
    if (!p.reached) continue;
    ++reached;
    const cd s = p.pole.value;
    const cd q = s * (g.tau * s + 1.0) * (r.filter_tau * s + 1.0) + g.K * g.kp * (s + g.K_ff);
    // relative to the size of the terms at |s|: rounding of the linearization (1e-8 as above)
    const double scale = std::abs(s) * (g.tau * std::abs(s) + 1) * (r.filter_tau * std::abs(s) + 1) +
                         g.K * g.kp * (std::abs(s) + g.K_ff);
    INFO("pole " << s << " residual " << std::abs(q) / scale);
    CHECK(std::abs(q) <= 1e-8 * scale);
  }
  CHECK(reached == 3);
}

// The sampled loop by hand, in its factored form (not the term-by-term form of
// steering_loop_sampled_hand): the ZOH discretisation of the drive K/(s (tau s + 1)) with a = e^(-h/tau),
//   G(z) = K ((h - tau (1 - a)) z + tau (1 - a) - a h) / ((z - 1)(z - a)),
// the discrete low-pass g/(z - 1 + g), g = 1 - e^(-h/tau_f), the angle error and the backward
// difference K_ff + (z - 1)/(h z), and the proportional PID kp.
static cd sampled_by_hand(const report::SteeringGains& g, double tau_f, double h, double w) {
  const cd z = std::exp(cd(0.0, w * h));
  const double a = std::exp(-h / g.tau), gf = 1.0 - std::exp(-h / tau_f);
  const cd G = g.K * ((h - g.tau * (1.0 - a)) * z + g.tau * (1.0 - a) - a * h) / ((z - 1.0) * (z - a));
  return g.kp * G * (gf / (z - 1.0 + gf)) * (g.K_ff + (z - 1.0) / (h * z));
}

TEST_CASE("report analysis: steering loop sampled as the experiment runs it: L_d(z) by hand to 1e-8") {
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false, kLowpass, kSampled);
  REQUIRE(r.has_sampled);
  const blocksim::Model m = blocksim::Model::load(kSteeringExp);
  const double h = m.parameters().find("loop.period")->number(0, 0);
  CHECK(r.period == h);                                   // the experiment's sampling
  CHECK(r.T_d.sample_time == h);                           // a discrete model of that period
  CHECK(r.pid_period == 0.0);                              // the experiment's PID is continuous
  const report::SteeringGains& g = r.gains;
  REQUIRE(g.ki == 0.0);
  REQUIRE(g.kd == 0.0);
  // The linearized discrete loop against L_d(z) by hand, up to the Nyquist frequency. Tolerance
  // 1e-8 relative: every block of the loop declares its exact Jacobian (error_estimate 0); what
  // remains is the rounding of the matrix exponential and of inverting T = 1/(1 + L) where |L| is
  // large (|L| ~ 1e5 at 0.1 rad/s: 1e-16 x 1e5 x a few).
  CHECK(r.T_d.error_estimate == 0.0);
  const double nyq = std::numbers::pi / h;
  const std::vector<double> w = {0.1, 1.0, 10.0, 60.0, 100.0, 300.0, 1000.0, 2500.0, nyq};
  const auto resp = engine::lti::freqresp(r.L_d.A, r.L_d.B, r.L_d.C, r.L_d.D, w, h);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const cd want = sampled_by_hand(g, r.filter_tau, h, w[k]);
    INFO("w = " << w[k] << ", L_d lin = " << resp[k](0, 0) << ", by hand = " << want);
    CHECK(std::abs(resp[k](0, 0) - want) <= 1e-8 * std::abs(want));
    // the report's term-by-term form is the same function
    CHECK(std::abs(report::steering_loop_sampled_hand(g, r.filter_tau, h, 0.0, w[k]) - want) <= 1e-10 * std::abs(want));
  }
  CHECK(r.max_rel_diff_d <= 1e-8);
  REQUIRE(r.w_d.back() == doctest::Approx(nyq).epsilon(1e-15));  // the Bode plot reaches pi/h
  // Margins: |L_d| = 1 at the gain crossover, PM = 180 + arg L_d there; a finite gain margin
  // (sampling adds phase without bound up to pi/h) where L_d is real and negative.
  const double wc = r.margins_d.gain_crossover;
  CHECK(std::abs(std::abs(sampled_by_hand(g, r.filter_tau, h, wc)) - 1.0) <= 1e-9);
  CHECK(r.margins_d.phase_margin ==
        doctest::Approx(180.0 + std::arg(sampled_by_hand(g, r.filter_tau, h, wc)) * 180.0 / std::numbers::pi)
            .epsilon(1e-9));
  REQUIRE(std::isfinite(r.margins_d.gain_margin));
  const cd Lpc = sampled_by_hand(g, r.filter_tau, h, r.margins_d.phase_crossover);
  CHECK(std::abs(Lpc.imag()) <= 1e-9 * std::abs(Lpc));
  CHECK(Lpc.real() < 0.0);
  CHECK(r.margins_d.gain_margin == doctest::Approx(1.0 / std::abs(Lpc)).epsilon(1e-9));
  // The sampling costs phase: less margin than the continuous loop through the same low-pass.
  CHECK(r.margins_d.phase_margin < r.margins_f.phase_margin);
  // The budget: the zero-order hold and the discrete filter each lag by about w h/2, the backward
  // difference lags the rate by h/2; and the parts add up to the margin lost (an identity).
  const double wh2 = wc * h / 2.0 * 180.0 / std::numbers::pi;
  CHECK(r.budget.w == wc);
  // O((w h)^3) from w h/2 for the hold and for the filter (w h ~ 0.1 here): within 2% of w h/2
  CHECK(std::abs(r.budget.hold + wh2) <= 0.02 * wh2);
  CHECK(std::abs(r.budget.filter + wh2) <= 0.02 * wh2);
  CHECK(r.budget.difference < 0.0);
  CHECK(r.budget.difference > -wh2);  // only the rate path lags, the angle path K_ff does not
  CHECK(r.margins_f.phase_margin - r.margins_d.phase_margin ==
        doctest::Approx(r.budget.shift - r.budget.total()).epsilon(1e-9));
  // Closed-loop poles: the roots of the numerator of 1 + L_d(z),
  //   h z (z - 1)(z - a)(z - 1 + g) + kp K g ((h - tau (1 - a)) z + tau (1 - a) - a h) ((K_ff h + 1) z - 1),
  // a quartic; each pole the command reaches is a root of it, with |z| < 1 (the loop is stable).
  const double a = std::exp(-h / g.tau), gf = 1.0 - std::exp(-h / r.filter_tau);
  int reached = 0;
  for (const auto& p : r.poles_d) {
    if (!p.reached) continue;
    ++reached;
    const cd z = p.pole.value;
    const cd q1 = h * z * (z - 1.0) * (z - a) * (z - 1.0 + gf);
    const cd q2 = g.kp * g.K * gf * ((h - g.tau * (1.0 - a)) * z + g.tau * (1.0 - a) - a * h) *
                  ((g.K_ff * h + 1.0) * z - 1.0);
    const double scale = std::abs(q1) + std::abs(q2);
    INFO("pole " << z << " residual " << std::abs(q1 + q2) / scale);
    CHECK(std::abs(q1 + q2) <= 1e-8 * scale);
    CHECK(std::abs(z) < 1.0);
    // damping and natural frequency of s = ln(z)/h
    const cd sp = std::log(z) / h;
    CHECK(p.pole.natural_frequency == doctest::Approx(std::abs(sp)).epsilon(1e-12));
  }
  CHECK(reached == 4);
}

TEST_CASE("report analysis: sampled steering loop with integral and derivative action, continuous and discrete PID") {
  // The term-by-term ZOH of C(s) K/(s (tau s + 1)) (ki, kd lines) and the discrete PID's C(z)
  // against the linearized sampled diagram at gains other than the experiment's. Tolerance as
  // above (1e-8 relative; exact Jacobians, rounding only).
  const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, kSteeringExp, false, kLowpass, kSampled);
  report::SteeringGains g = r.gains;
  g.ki = 4.0;
  g.kd = 0.02;
  const double h = r.period;
  auto t17 = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  for (const double pid_period : {0.0, h}) {
    blocksim::Options o;
    o.sets = {{"K_ff", t17(g.K_ff)}, {"kp", t17(g.kp)}, {"ki", "4"}, {"kd", "0.02"},
              {"n", t17(g.n)}, {"motor_tau", t17(g.tau)},
              {"motor_gain", t17(g.K)}, {"filter_tau", t17(r.filter_tau)},
              {"period", t17(h)}, {"pid_period", pid_period == 0.0 ? "0" : t17(h)}};
    const blocksim::Model m = blocksim::Model::load(kSampled, o);
    const report::OpenLoop ol = report::open_loop_at(m, "loop.e.out", h);
    CHECK(ol.T.sample_time == h);
    const std::vector<double> w = {0.1, 3.0, 30.0, 100.0, 700.0, std::numbers::pi / h};
    const auto resp = engine::lti::freqresp(ol.L.A, ol.L.B, ol.L.C, ol.L.D, w, h);
    for (std::size_t k = 0; k < w.size(); ++k) {
      const cd want = report::steering_loop_sampled_hand(g, r.filter_tau, h, pid_period, w[k]);
      INFO("PID period " << pid_period << ", w = " << w[k] << ", lin = " << resp[k](0, 0) << ", by hand = " << want);
      CHECK(std::abs(resp[k](0, 0) - want) <= 1e-8 * std::abs(want));
    }
  }
  CHECK_THROWS_AS(report::steering_loop_sampled_hand(g, r.filter_tau, h, 2 * h, 1.0), std::invalid_argument);
}

TEST_CASE("report analysis: experiment gains: the steering loop's margins as run are the sampled loop's") {
  int sampled = 0;
  for (const auto& x : report::experiment_gains(kCobot)) {
    if (!x.sampled) continue;
    ++sampled;
    INFO(x.experiment);
    const report::SteeringLoopResult r = report::analyse_steering_loop(kSteering, x.experiment, false, kLowpass, kSampled);
    CHECK(x.period == r.period);
    CHECK(x.margins_d.phase_margin == doctest::Approx(r.margins_d.phase_margin).epsilon(1e-9));
    CHECK(x.margins_d.gain_crossover == doctest::Approx(r.margins_d.gain_crossover).epsilon(1e-9));
    CHECK(x.margins_d.gain_margin == doctest::Approx(r.margins_d.gain_margin).epsilon(1e-9));
    CHECK(x.margins_d.phase_crossover == doctest::Approx(r.margins_d.phase_crossover).epsilon(1e-9));
  }
  CHECK(sampled >= 1);  // exp_7_3_line_steering_loop.xml
}

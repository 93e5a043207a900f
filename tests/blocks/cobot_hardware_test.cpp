// Tests of the prototype hardware blocks (blocks/cobot/plant.*, steering_motor.*, sensors.*):
// the proposed plant of Appendix B (P-7), the steering motor of Fig 7.5, the encoder chain of
// Fig 7.2 and the measuring-arm kinematics of Fig 7.3.

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/plant.h"
#include "blocks/cobot/sensors.h"
#include "blocks/cobot/steering_motor.h"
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
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
constexpr double kPi = std::numbers::pi;

// Every block library (the hardware and control blocks among them).
const engine::Registry& registry() {
  static const engine::Registry reg = [] {
    engine::Registry r;
    blocks::register_all(r);
    return r;
  }();
  return reg;
}

// Load, compile and run a diagram with this file's registry (tests/support/run_diagram.cpp).
engine::RunResult run(const std::string& attrs, const std::string& body) {
  const std::string xml = "<diagram name=\"t\" " + attrs + ">\n" + body + "</diagram>\n";
  std::shared_ptr<engine::Diagram> d = engine::load_diagram_text(xml, "test.xml", registry());
  engine::Simulation sim(engine::compile(d), engine::resolve_settings(d->settings, {}, "test.xml"));
  return sim.run();
}

std::string lit(const Eigen::VectorXd& v) {
  return engine::format_value(Eigen::MatrixXd(v));
}

const Vec3 kAlpha(-kPi / 6, kPi / 2, 7 * kPi / 6);  // SPEC 5.1
const std::string kTight = R"(solver="cvode-bdf" rtol="1e-10" atol="1e-12")";

// Body-frame steering angles of the rigid rotation about the helix axis (c = 1), Fig 7.15
// facts: phi^C = pi/2 + arg(a + l e^{j alpha_i}).
Vec3 helix_c1_angles(double a, double l) {
  Vec3 phi;
  for (int i = 0; i < 3; ++i)
    phi[i] = kPi / 2 + std::atan2(l * std::sin(kAlpha[i]), a + l * std::cos(kAlpha[i]));
  return phi;
}

}  // namespace

// ---- CobotPlant -----------------------------------------------------------------------------

TEST_CASE("CobotPlant: ports, state and declared feedthrough (Appendix B)") {
  auto p = tests::make_block("CobotPlant", {{"q0", "[0.464 0 0 0.2]"}});
  tests::BlockHarness h(*p);
  CHECK(h.input_names() == Strings{"U_push", "phi_c", "T_ref"});
  CHECK(h.output_names() == Strings{"R", "l", "R_dot", "l_dot", "phi", "theta_dot"});
  for (const char* in : {"U_push", "phi_c", "T_ref"}) {
    CAPTURE(in);
    CHECK_FALSE(h.feeds_through(in, "R"));
    CHECK_FALSE(h.feeds_through(in, "l"));
    CHECK(h.feeds_through(in, "R_dot"));
    CHECK(h.feeds_through(in, "l_dot"));
    CHECK(h.feeds_through(in, "theta_dot"));
  }
  CHECK(h.feeds_through("phi_c", "phi"));
  CHECK_FALSE(h.feeds_through("U_push", "phi"));
  CHECK_NEAR(h.states(), tests::vec({0.464, 0, 0, 0.2}), tests::kExact);
  // Default alpha is SPEC 5.1's; q0's theta is scaled by l_u into the state R_3 = l_u theta.
  const auto& plant = dynamic_cast<const blocks::CobotPlant&>(*p);
  CHECK_NEAR(plant.alpha(), kAlpha, tests::kRoundoff);
  auto q = tests::make_block("CobotPlant", {{"q0", "[1 2 0.5 0.2]"}, {"l_u", "2"}});
  CHECK_NEAR(tests::BlockHarness(*q).states(), tests::vec({1, 2, 1.0, 0.2}), tests::kExact);
}

TEST_CASE("CobotPlant: the null vector satisfies A w = 0 (B-1), |w| = 1, T_ref . w > 0") {
  std::mt19937 rng(20260112);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pos(-1.0, 1.0), size(0.05, 0.3);
  std::normal_distribution<double> normal;
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec4 q(pos(rng), pos(rng), angle(rng), size(rng));
    const Vec3 phi_c(angle(rng), angle(rng), angle(rng));
    const Vec3 T = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    const double U = pos(rng);
    const Eigen::Matrix<double, 3, 4> A = blocks::cobot::plant_constraint(q, phi_c, kAlpha, 1.0);
    // The unnormalised minors are an exact null vector up to rounding of 3x3 determinants.
    CHECK_NEAR(A * blocks::cobot::null_vector_minors(A), Vec3::Zero(), tests::kRoundoff);
    blocks::cobot::PlantMotion m;
    try {
      m = blocks::cobot::plant_motion(q, phi_c, T, U, kAlpha, 1.0);
    } catch (const std::domain_error&) {
      continue;  // a random push direction may be orthogonal to the motion (not in 500 here)
    }
    ++checked;
    // |A w| <= 1e-12: entries of A are <= 1 (l/l_u <= 0.3) and w is a unit vector; the
    // smallest |minors| drawn here is far from the 1e-9 rank guard.
    CHECK_NEAR(A * m.w, Vec3::Zero(), tests::kRoundoff);
    CHECK(m.w.norm() == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(T.dot(m.w.head<3>()) > 0.0);  // sign convention of Appendix B
    // Consequence: the push speed is the speed along T_ref, T_ref . R_dot = U_push.
    CHECK(T.dot(m.q_dot.head<3>()) == doctest::Approx(U).epsilon(1e-12).scale(1.0));
    CHECK_NEAR(A * m.q_dot, Vec3::Zero(), tests::kRoundoff);  // non-slipping wheels
  }
  CHECK(checked >= 490);
}

TEST_CASE("CobotPlant: straight line, all phi = pi/2, theta = 0: moves along +Y at U_push") {
  // E-7.3L nominal: the reference steering angles of the line are pi/2 (Fig 7.9); with theta
  // = 0 the body and world angles agree.
  auto p = tests::make_block("CobotPlant", {{"q0", "[0.464 0.1 0 0.2]"}});
  tests::BlockHarness h(*p);
  h.set("U_push", 0.1).set("phi_c", {kPi / 2, kPi / 2, kPi / 2}).set("T_ref", {0.0, 1.0, 0.0});
  CHECK_NEAR(h.eval("R_dot"), tests::vec({0.0, 0.1, 0.0}), tests::kRoundoff);
  CHECK_NEAR(h.eval("l_dot"), tests::vec({0.0}), tests::kRoundoff);
  CHECK_NEAR(h.eval("theta_dot"), tests::vec({0.0}), tests::kRoundoff);
  CHECK_NEAR(h.derivatives(), tests::vec({0.0, 0.1, 0.0, 0.0}), tests::kRoundoff);
  CHECK_NEAR(h.eval("phi"), tests::vec({kPi / 2, kPi / 2, kPi / 2}), tests::kRoundoff);
  CHECK_NEAR(h.eval("R"), tests::vec({0.464, 0.1, 0.0}), tests::kExact);
  CHECK(h.eval_scalar("l") == 0.2);
  // Pulled back: the same steering, negative speed.
  h.set("U_push", -0.1);
  CHECK_NEAR(h.eval("R_dot"), tests::vec({0.0, -0.1, 0.0}), tests::kRoundoff);

  // Through the engine (CVODE): Y = 0.1 + 0.1 t, X, theta and l constant.
  const double rtol = 1e-10, atol = 1e-12;
  const engine::RunResult r = run(R"(t_end="4" output_step="0.1" )" + kTight,
                                  R"(<block id="U" type="Constant" value="0.1"/>
             <block id="phi" type="Constant" value="[pi/2 pi/2 pi/2]"/>
             <block id="T" type="Constant" value="[0 1 0]"/>
             <block id="plant" type="CobotPlant" q0="[0.464 0.1 0 0.2]"/>
             <connect from="U.out" to="plant.U_push"/>
             <connect from="phi.out" to="plant.phi_c"/>
             <connect from="T.out" to="plant.T_ref"/>
             <log signal="plant.R" name="R"/>
             <log signal="plant.l" name="l"/>)");
  REQUIRE(r.completed);
  const Eigen::VectorXd t = r.log.column("t");
  CHECK_NEAR(r.log.column("R[1]"), Eigen::VectorXd::Constant(t.size(), 0.464), tests::kRoundoff);
  CHECK_NEAR(r.log.column("R[2]"), Eigen::VectorXd((0.1 + 0.1 * t.array()).matrix()),
             tests::solver_tol(rtol, atol));
  CHECK_NEAR(r.log.column("R[3]"), Eigen::VectorXd::Zero(t.size()), tests::kRoundoff);
  CHECK_NEAR(r.log.column("l"), Eigen::VectorXd::Constant(t.size(), 0.2), tests::kRoundoff);
}

TEST_CASE("CobotPlant: helix c = 1 steering (Fig 7.15 facts) rotates the robot rigidly") {
  // Body-frame reference angles of the c = 1 helix at l = 0.22: constant, SPEC section 6 /
  // ER-18 give (1.40429, 2.01354, 1.18837) rad (printed to 5 decimals).
  const double a = 0.464, l = 0.22, k = std::sqrt(a * a + 1.0), U = 0.1;
  const Vec3 phi_c = helix_c1_angles(a, l);
  CHECK_NEAR(phi_c, Vec3(1.40429, 2.01354, 1.18837), (tests::Tol{5e-6, 0.0}));

  // At a point of the helix (p = theta for c = 1) the motion is along the tangent: R_dot =
  // U T (T is a unit vector and T . R_dot = U), l_dot = 0.
  const double p0 = 0.35685;  // polar angle of the E-7.3H start (SPEC 5.3)
  const Vec4 q0(a * std::cos(p0), a * std::sin(p0), p0, l);
  const Vec3 T0(-(a / k) * std::sin(p0), (a / k) * std::cos(p0), 1.0 / k);  // S-58
  blocks::CobotPlant block("plant", q0, kAlpha, 1.0);
  tests::BlockHarness h(block);
  h.set("U_push", U).set("phi_c", Eigen::MatrixXd(phi_c)).set("T_ref", Eigen::MatrixXd(T0));
  CHECK_NEAR(h.eval("R_dot"), Eigen::VectorXd(U * T0), tests::kRoundoff);
  CHECK(std::abs(h.eval_scalar("l_dot")) < 1e-13);
  CHECK(h.eval_scalar("theta_dot") == doctest::Approx(U / k).epsilon(1e-12));  // S-66

  // Through the engine: T_ref from the pose (p = theta), 4 s at 0.1 m/s (P-8). The centre
  // stays on the circle of radius a at polar angle theta, theta = p0 + U t / k, l constant.
  const double rtol = 1e-10, atol = 1e-12;
  const std::string body = std::string(R"xml(<param name="a" value="0.464"/>
         <param name="k" value="sqrt(a^2 + 1)"/>
         <block id="U" type="Constant" value="0.1"/>
         <block id="T" type="Fcn" expr="-(a/k)*sin(u[3]), (a/k)*cos(u[3]), 1/k"/>)xml") +
                           R"(<block id="phi" type="Constant" value=")" + lit(phi_c) + R"("/>
         <block id="plant" type="CobotPlant" q0=")" +
                           lit(q0) + R"("/>
         <connect from="U.out" to="plant.U_push"/>
         <connect from="phi.out" to="plant.phi_c"/>
         <connect from="plant.R" to="T.in"/>
         <connect from="T.out" to="plant.T_ref"/>
         <log signal="plant.R" name="R"/>
         <log signal="plant.l" name="l"/>)";
  const engine::RunResult r = run(R"(t_end="4" output_step="0.05" )" + kTight, body);
  REQUIRE(r.completed);
  const Eigen::ArrayXd t = r.log.column("t").array();
  const Eigen::ArrayXd X = r.log.column("R[1]").array(), Y = r.log.column("R[2]").array();
  const Eigen::ArrayXd theta = r.log.column("R[3]").array();
  const Eigen::ArrayXd theta_exact = p0 + U * t / k;
  const auto tol = tests::solver_tol(rtol, atol);
  MESSAGE("helix c = 1: max ||(X, Y)| - a| = "
          << ((X.square() + Y.square()).sqrt() - a).abs().maxCoeff()
          << ", max |theta - exact| = " << (theta - theta_exact).abs().maxCoeff());
  CHECK_NEAR(Eigen::VectorXd(theta), Eigen::VectorXd(theta_exact), tol);
  CHECK_NEAR(Eigen::VectorXd((X.square() + Y.square()).sqrt()),
             Eigen::VectorXd::Constant(t.size(), a), tol);
  CHECK_NEAR(Eigen::VectorXd(a * theta_exact.cos()), Eigen::VectorXd(X), tol);
  CHECK_NEAR(Eigen::VectorXd(a * theta_exact.sin()), Eigen::VectorXd(Y), tol);
  CHECK_NEAR(r.log.column("l"), Eigen::VectorXd::Constant(t.size(), l), tol);
}

TEST_CASE("CobotPlant: singular configurations throw std::domain_error - the run stops") {
  auto p = tests::make_block("CobotPlant", {{"q0", "[0 0 0 0]"}});
  tests::BlockHarness h(*p);
  // l = 0 with parallel wheels: every row is [-sin phi, cos phi, 0, sin(psi_i - phi)], rank 2.
  h.set("U_push", 0.1).set("phi_c", {0.3, 0.3, 0.3}).set("T_ref", {0.0, 1.0, 0.0});
  CHECK_THROWS_WITH_AS(h.eval("R_dot"), doctest::Contains("rank < 3"), std::domain_error);
  CHECK_THROWS_AS(h.derivatives(), std::domain_error);
  // The line steering moves along Y only: a push direction along X cannot be met.
  auto line = tests::make_block("CobotPlant", {{"q0", "[0.464 0 0 0.2]"}});
  tests::BlockHarness g(*line);
  g.set("U_push", 0.1).set("phi_c", {kPi / 2, kPi / 2, kPi / 2}).set("T_ref", {1.0, 0.0, 0.0});
  CHECK_THROWS_WITH_AS(g.eval("R_dot"), doctest::Contains("orthogonal to T_ref"),
                       std::domain_error);
  // In a diagram the engine names the block and keeps the partial result.
  const engine::RunResult r = run(R"(t_end="1" output_step="0.1" )" + kTight,
                                  R"(<block id="U" type="Constant" value="0.1"/>
             <block id="phi" type="Constant" value="[0.3 0.3 0.3]"/>
             <block id="T" type="Constant" value="[0 1 0]"/>
             <block id="plant" type="CobotPlant" q0="[0 0 0 0]"/>
             <connect from="U.out" to="plant.U_push"/>
             <connect from="phi.out" to="plant.phi_c"/>
             <connect from="T.out" to="plant.T_ref"/>
             <log signal="plant.R_dot" name="R_dot"/>)");
  CHECK_FALSE(r.completed);
  REQUIRE(r.error.has_value());
  CHECK(r.error->info().block == "plant");
  CHECK(std::string(r.error->what()).find("rank < 3") != std::string::npos);
}

TEST_CASE("CobotPlant: rejected parameters") {
  using doctest::Contains;
  CHECK_THROWS_WITH_AS(tests::make_block("CobotPlant", {}), Contains("q0"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("CobotPlant", {{"q0", "[0 0 0]"}}),
                       Contains("expected 4 values [X0 Y0 theta0 l0] (m, m, rad, m), got 3"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("CobotPlant", {{"q0", "[0 0 0 0.2]"}, {"alpha", "[0 1]"}}),
                       Contains("expected 3 module angles [rad], got 2 values"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("CobotPlant", {{"q0", "[0 0 0 0.2]"}, {"l_u", "0"}}),
                       Contains("l_u > 0 m/rad, got 0"), engine::ParameterError);
}

// ---- SteeringMotor --------------------------------------------------------------------------

TEST_CASE("SteeringMotor: tau omega' = K cmd - omega, phi' = omega - analytic step response") {
  auto m = tests::make_block("SteeringMotor", {{"tau", "0.05"}, {"gain", "2"}, {"phi0", "[0.1 0.2 0.3]"}});
  tests::BlockHarness h(*m);
  CHECK(h.input_names() == Strings{"cmd"});
  CHECK(h.output_names() == Strings{"phi_c", "omega"});
  CHECK_FALSE(h.feeds_through("cmd", "phi_c"));
  CHECK_FALSE(h.feeds_through("cmd", "omega"));
  h.set("cmd", {1.0, 2.0, -1.0});
  h.set_states(tests::vec({0.1, 0.2, 0.3, 0.5, 0.0, -1.0}));
  CHECK_NEAR(h.derivatives(),
             tests::vec({0.5, 0.0, -1.0, (2 * 1.0 - 0.5) / 0.05, (2 * 2.0) / 0.05, (-2.0 + 1.0) / 0.05}),
             tests::kRoundoff);
  // Defaults: tau = 0.02, K = 1, phi0 = 0 broadcast to the command's size.
  auto d = tests::make_block("SteeringMotor", {});
  tests::BlockHarness hd(*d);
  hd.set("cmd", {1.0, 1.0, 1.0});
  CHECK_NEAR(hd.states(), Eigen::VectorXd::Zero(6), tests::kExact);
  CHECK_NEAR(hd.derivatives(), tests::vec({0, 0, 0, 50, 50, 50}), tests::kRoundoff);

  // Step from rest: omega = K c (1 - e^(-t/tau)), phi = phi0 + K c (t - tau (1 - e^(-t/tau))).
  // The initial angles come through the phi0 port (read at t0).
  const double tau = 0.05, K = 2, rtol = 1e-10, atol = 1e-12;
  const engine::RunResult r = run(R"(t_end="0.5" output_step="0.01" )" + kTight,
                                  R"(<block id="cmd" type="Constant" value="[1 2 -1]"/>
             <block id="phi0" type="Constant" value="[0.1 0.2 0.3]"/>
             <block id="motor" type="SteeringMotor" tau="0.05" gain="2" phi0="port"/>
             <connect from="cmd.out" to="motor.cmd"/>
             <connect from="phi0.out" to="motor.phi0"/>
             <log signal="motor.phi_c" name="phi"/>
             <log signal="motor.omega" name="omega"/>)");
  REQUIRE(r.completed);
  const Eigen::ArrayXd t = r.log.column("t").array();
  const Eigen::ArrayXd lag = 1 - (-t / tau).exp();
  const double c[3] = {1, 2, -1}, phi0[3] = {0.1, 0.2, 0.3};
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    const std::string j = "[" + std::to_string(i + 1) + "]";
    CHECK_NEAR(r.log.column("omega" + j), Eigen::VectorXd(K * c[i] * lag),
               tests::solver_tol(rtol, atol));
    // phi_3 passes through zero: CVODE bounds the error by the state's size along the way
    // (rtol |phi| accumulated while |phi| ~ 0.3..1), so the relative part is taken on the
    // largest |phi| of the run rather than on the current value.
    const Eigen::ArrayXd phi_exact = phi0[i] + K * c[i] * (t - tau * lag);
    const double scale = phi_exact.abs().maxCoeff();
    CHECK_NEAR(r.log.column("phi" + j), Eigen::VectorXd(phi_exact),
               (tests::Tol{10 * (atol + rtol * scale), 0.0}));
  }
  CHECK_THROWS_WITH_AS(tests::make_block("SteeringMotor", {{"tau", "0"}}), doctest::Contains("tau > 0 s"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("SteeringMotor", {{"phi0", "[0 0 0]"}, {"omega0", "[0 0]"}}),
                       doctest::Contains("or a scalar, got 2"), engine::ParameterError);
}

// ---- Encoder and EncoderToAngle -------------------------------------------------------------

TEST_CASE("Encoder: counts = floor(ratio angle N / 2 pi), sampled (Fig 7.2)") {
  auto e = tests::make_block("Encoder", {{"counts_per_rev", "1000"}, {"period", "0.001"}});
  CHECK(e->sample_time().is_discrete());
  CHECK(e->sample_time().period == 0.001);
  tests::BlockHarness h(*e);
  CHECK(h.feeds_through("angle", "counts"));
  const double step = 2 * kPi / 1000;  // one count
  h.set("angle", {0.0, 0.5 * step, step, 2.5 * step, -0.1 * step, -step, 1000 * step});
  CHECK_NEAR(h.eval("counts"), tests::vec({0, 0, 1, 2, -1, -1, 1000}), tests::kExact);
  // Gear 1:10 (the encoder turns 10 times per joint turn, SPEC 4.10).
  auto g = tests::make_block("Encoder", {{"counts_per_rev", "1000"}, {"period", "0.001"}, {"ratio", "10"}});
  tests::BlockHarness hg(*g);
  hg.set("angle", {step, 0.05 * step});
  CHECK_NEAR(hg.eval("counts"), tests::vec({10, 0}), tests::kExact);
  CHECK_THROWS_WITH_AS(tests::make_block("Encoder", {{"counts_per_rev", "10.5"}, {"period", "0.001"}}),
                       doctest::Contains("integer number of counts per revolution >= 1, got 10.5"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Encoder", {{"counts_per_rev", "100"}}), doctest::Contains("period"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(
      tests::make_block("Encoder", {{"counts_per_rev", "100"}, {"period", "0.001"}, {"ratio", "0"}}),
      doctest::Contains("non-zero gear ratio"), engine::ParameterError);
}

TEST_CASE("EncoderToAngle inverts Encoder within one count - counts -> angle -> counts exact") {
  const double N = 2048, ratio = 10, offset = 0.25;
  auto enc = tests::make_block("Encoder", {{"counts_per_rev", "2048"}, {"period", "0.001"}, {"ratio", "10"}});
  auto toa = tests::make_block("EncoderToAngle", {{"counts_per_rev", "2048"}, {"ratio", "10"}});
  auto toa_off =
      tests::make_block("EncoderToAngle", {{"counts_per_rev", "2048"}, {"ratio", "10"}, {"offset", "0.25"}});
  tests::BlockHarness he(*enc), ha(*toa), hao(*toa_off);
  CHECK(ha.feeds_through("counts", "angle"));
  const double resolution = 2 * kPi / (N * ratio);  // joint angle per count
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double theta = angle(rng);
    he.set("angle", theta);
    const double counts = he.eval_scalar("counts");
    ha.set("counts", counts);
    const double back = ha.eval_scalar("angle");
    // Rounded down to the resolution: 0 <= theta - back < one count (plus rounding).
    CHECK(theta - back >= -1e-12);
    CHECK(theta - back < resolution + 1e-12);
    hao.set("counts", counts);
    CHECK(hao.eval_scalar("angle") == doctest::Approx(back + offset).epsilon(1e-14));
    // And the angle of a count maps back to the same count.
    he.set("angle", back);
    CHECK(he.eval_scalar("counts") == counts);
  }
  ha.set("counts", {0.0, 1.0, -2048.0 * 10});
  CHECK_NEAR(ha.eval("angle"), tests::vec({0.0, resolution, -2 * kPi}), tests::kRoundoff);
}

TEST_CASE("Fig 7.2 chain: encoder, to-angle, low-pass (P-6), backward difference on a ramp") {
  // Joint turning at 0.5 rad/s through a 1:10 belt onto a 4096-count encoder, sampled at 1 ms;
  // first-order filter tau = 20 ms; backward-difference rate (P-6).
  const engine::RunResult r = run(R"(t_end="1" output_step="0.001" )" + kTight,
                                  R"(<block id="joint" type="Ramp" slope="0.5" start_time="0"/>
             <block id="enc" type="Encoder" counts_per_rev="4096" ratio="10" period="0.001"/>
             <block id="rad" type="EncoderToAngle" counts_per_rev="4096" ratio="10"/>
             <block id="lp" type="FirstOrder" tau="0.02" period="0.001"/>
             <block id="rate" type="BackwardDifference" period="0.001"/>
             <connect from="joint.out" to="enc.angle"/>
             <connect from="enc.counts" to="rad.counts"/>
             <connect from="rad.angle" to="lp.in"/>
             <connect from="lp.out" to="rate.in"/>
             <log signal="joint.out" name="theta"/>
             <log signal="rad.angle" name="meas"/>
             <log signal="rate.out" name="rate"/>)");
  REQUIRE(r.completed);
  const Eigen::ArrayXd t = r.log.column("t").array(), theta = r.log.column("theta").array();
  const Eigen::ArrayXd meas = r.log.column("meas").array(), rate = r.log.column("rate").array();
  const double res = 2 * kPi / (4096 * 10);
  CHECK((theta - meas).minCoeff() >= -1e-12);  // quantised down, within one count
  CHECK((theta - meas).maxCoeff() < res + 1e-12);
  // After 10 tau the filter's ramp lag is constant, so the rate is the slope up to the
  // filtered quantisation noise ~ (1 - e^-0.05) res / T = 7.5e-3 rad/s.
  const Eigen::ArrayXd late = (t > 0.2).select(rate - 0.5, 0.0);
  MESSAGE("max |rate - 0.5| after 0.2 s: " << late.abs().maxCoeff());
  CHECK(late.abs().maxCoeff() < 0.02);
}

// ---- ArmKinematics --------------------------------------------------------------------------

TEST_CASE("ArmKinematics: hand cases of (3.6)-(3.8) / S-9..S-11") {
  auto arm = tests::make_block("ArmKinematics", {{"d1", "0.3"}, {"d2", "0.25"}});
  tests::BlockHarness h(*arm);
  CHECK(h.input_names() == Strings{"q", "q_dot"});
  CHECK(h.output_names() == Strings{"R", "R_dot"});
  CHECK(h.feeds_through("q", "R"));
  CHECK_FALSE(h.feeds_through("q_dot", "R"));
  CHECK(h.feeds_through("q_dot", "R_dot"));
  h.set("q", {0.0, 0.0, 0.0}).set("q_dot", {1.0, 0.0, 0.0});
  CHECK_NEAR(h.eval("R"), tests::vec({0.55, 0.0, 0.0}), tests::kRoundoff);      // arm stretched along X
  CHECK_NEAR(h.eval("R_dot"), tests::vec({0.0, 0.55, 1.0}), tests::kRoundoff);  // rigid turn about base
  h.set("q", {kPi / 2, -kPi / 2, 0.4}).set("q_dot", {0.0, 1.0, -1.0});
  CHECK_NEAR(h.eval("R"), tests::vec({0.25, 0.3, 0.4}), tests::kRoundoff);  // elbow at (0, d1)
  CHECK_NEAR(h.eval("R_dot"), tests::vec({0.0, 0.25, 0.0}), tests::kRoundoff);
  auto lu = tests::make_block("ArmKinematics", {{"d1", "0.3"}, {"d2", "0.25"}, {"l_u", "2"}});
  tests::BlockHarness g(*lu);
  g.set("q", {0.1, 0.2, 0.3}).set("q_dot", {1.0, 1.0, 1.0});
  CHECK(g.eval("R")[2] == doctest::Approx(2 * 0.6));
  CHECK(g.eval("R_dot")[2] == doctest::Approx(2 * 3.0));
  CHECK_THROWS_WITH_AS(tests::make_block("ArmKinematics", {{"d1", "0"}, {"d2", "0.25"}}),
                       doctest::Contains("link length > 0 m, got 0"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("ArmKinematics", {{"d1", "0.3"}}), doctest::Contains("d2"),
                       engine::ParameterError);
}

TEST_CASE("ArmKinematics: R_dot (S-12) equals central differences of R along q + t q_dot") {
  auto arm = tests::make_block("ArmKinematics", {{"d1", "0.35"}, {"d2", "0.3"}});
  tests::BlockHarness h(*arm);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-2.0, 2.0);
  const double eps = 1e-5;  // h = 1e-5 max(1, |t|) at t = 0 (kFiniteDiff)
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    const Eigen::Vector3d qd(rate(rng), rate(rng), rate(rng));
    h.set("q", Eigen::MatrixXd(q + eps * qd)).set("q_dot", Eigen::MatrixXd(qd));
    const Eigen::VectorXd plus = h.eval("R");
    h.set("q", Eigen::MatrixXd(q - eps * qd));
    const Eigen::VectorXd minus = h.eval("R");
    h.set("q", Eigen::MatrixXd(q));
    CHECK_NEAR(h.eval("R_dot"), Eigen::VectorXd((plus - minus) / (2 * eps)), tests::kFiniteDiff);
  }
}

// ---- Datasheets -----------------------------------------------------------------------------

// The datasheets themselves (ports, examples, equation references) are checked for every
// registered type by tests/engine/block_docs_test.cpp.
TEST_CASE("cobot family: the five hardware types are registered in category cobot") {
  for (const std::string& type :
       Strings{"ArmKinematics", "CobotPlant", "Encoder", "EncoderToAngle", "SteeringMotor"}) {
    CAPTURE(type);
    const engine::Registry::Entry* e = registry().find(type);
    REQUIRE(e != nullptr);
    CHECK(e->doc.category == "cobot");
  }
}

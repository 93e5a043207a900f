// Tests of the inverse kinematics (blocks/arm/kinematics.h solve_ik, dh_chain.h
// InverseKinematics; Fig 2.14, SPEC 4.14, 8.5) on the provisional KR 125 table (SPEC 8.6):
// FK(IK(pose)) = pose on random reachable poses drawn from the joint limits, the limits
// respected, the warm start kept as a discrete state, and an unreachable target as a run-time
// error naming the block and the time. Also the drive and error-check blocks of Fig 2.14 and
// the library's datasheets.

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include "blocks/arm/kinematics.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

using blocks::arm::DhTable;
constexpr double kDeg = std::numbers::pi / 180.0;
const char* kKr125 =
    "[0.410 -90 0.865 0 -1 -185 185; 1.000 0 0 0 1 -130 3; 0.045 90 0 -90 1 -120 148;"
    " 0 -90 -1.000 0 1 -350 350; 0 90 0 0 1 -120 120; 0 180 -0.210 180 1 -350 350]";

DhTable kr125() {
  const double r[6][7] = {{0.410, -90, 0.865, 0, -1, -185, 185}, {1.000, 0, 0, 0, 1, -130, 3},
                          {0.045, 90, 0, -90, 1, -120, 148},     {0, -90, -1.000, 0, 1, -350, 350},
                          {0, 90, 0, 0, 1, -120, 120},           {0, 180, -0.210, 180, 1, -350, 350}};
  DhTable t(6);
  for (int j = 0; j < 6; ++j)
    t[j] = blocks::arm::Joint{r[j][0], r[j][1] * kDeg, r[j][2], r[j][3] * kDeg, r[j][4],
                              r[j][5] * kDeg, r[j][6] * kDeg};
  return t;
}

double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(A * B.transpose())).angle();
}

}  // namespace

TEST_CASE("IK: FK(IK(pose)) = pose within 1e-9 m and 1e-9 rad on random reachable poses") {
  const DhTable t = kr125();
  std::mt19937 rng(2014);
  blocks::arm::IkOptions opt;  // tolerances 1e-11 m / rad: the 1e-9 check has margin 100
  int tested = 0, total_iterations = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q(6), start(6);
    for (int j = 0; j < 6; ++j)
      q[j] = std::uniform_real_distribution<double>(t[j].lower, t[j].upper)(rng);
    // Away from the wrist singularity (A5 = 0) and the limits' corners the pose is regular;
    // the warm start is 0.1 rad away per joint (a sample of a planned motion is far closer).
    if (std::abs(std::sin(q[4])) < 0.1) continue;
    for (int j = 0; j < 6; ++j)
      start[j] = std::clamp(q[j] + std::uniform_real_distribution<double>(-0.1, 0.1)(rng),
                            t[j].lower, t[j].upper);
    const Eigen::Matrix4d target = blocks::arm::forward(t, q);
    const auto r = blocks::arm::solve_ik(t, target, start, opt);
    REQUIRE(r.converged);
    const Eigen::Matrix4d got = blocks::arm::forward(t, r.q);
    CHECK((got.topRightCorner<3, 1>() - target.topRightCorner<3, 1>()).norm() <= 1e-9);
    CHECK(angle_between(got.topLeftCorner<3, 3>(), target.topLeftCorner<3, 3>()) <= 1e-9);
    for (int j = 0; j < 6; ++j) {
      CHECK(r.q[j] >= t[j].lower);
      CHECK(r.q[j] <= t[j].upper);
    }
    ++tested;
    total_iterations += r.iterations;
  }
  CHECK(tested > 200);
  MESSAGE("IK: " << tested << " poses, mean " << double(total_iterations) / tested
                 << " iterations");
}

TEST_CASE("IK: joint limits are respected even when the unconstrained solution violates them") {
  // A 2-link planar arm whose second joint is limited to [0, 0.5]: the target needs q2 = -0.8,
  // so the solver stays at the limit and reports no convergence (it never returns q2 < 0).
  const DhTable t = {blocks::arm::Joint{1, 0, 0, 0, 1, -3, 3},
                     blocks::arm::Joint{1, 0, 0, 0, 1, 0.0, 0.5}};
  const Eigen::Vector2d q_truth(0.3, -0.8);
  const auto r = blocks::arm::solve_ik(t, blocks::arm::forward(t, q_truth), Eigen::Vector2d(0, 0.2),
                                       blocks::arm::IkOptions{});
  CHECK_FALSE(r.converged);
  CHECK(r.q[1] >= 0.0);
  CHECK(r.position_error > 1e-3);
}

TEST_CASE("InverseKinematics block: discrete, warm start kept as the discrete state 'q'") {
  const auto ik = tests::make_block("InverseKinematics", {{"dh", kKr125},
                                                          {"angles", "deg"},
                                                          {"q0", "[-20 -80 100 0 40 0]"},
                                                          {"period", "0.01"}});
  CHECK(ik->sample_time().is_discrete());
  CHECK(ik->sample_time().period == 0.01);
  tests::BlockHarness h(*ik);
  CHECK(h.output_names() == std::vector<std::string>{"q", "status"});
  CHECK(h.feeds_through("p", "q"));
  const DhTable t = kr125();
  Eigen::VectorXd q(6);
  q << -18, -79, 99, 2, 41, 1;
  q *= kDeg;
  const Eigen::Matrix4d target = blocks::arm::forward(t, q);
  h.set("p", Eigen::MatrixXd(target.topRightCorner<3, 1>()))
      .set("R", Eigen::MatrixXd(target.topLeftCorner<3, 3>()));
  CHECK_NEAR(h.eval("q"), q, tests::Tol{1e-9, 0});
  const Eigen::VectorXd status = h.eval("status");
  CHECK(status[0] == 1.0);
  CHECK(status[1] >= 1.0);
  CHECK(status[2] <= 1e-11);
  // The discrete update stores the solution; the next sample at the same target needs none.
  CHECK_NEAR(h.update_discrete(), q, tests::Tol{1e-9, 0});
  CHECK(h.eval("status")[1] == 0.0);
  CHECK_THROWS_WITH_AS(tests::make_block("InverseKinematics", {{"dh", kKr125},
                                                               {"angles", "deg"},
                                                               {"q0", "[0 10 0 0 0 0]"}}),
                       doctest::Contains("joint 2: initial value"), engine::ParameterError);
}

TEST_CASE("InverseKinematics: an unreachable target is a run-time error naming block and time") {
  const std::string xml = std::string(R"(<diagram name="ik_unreachable" t_end="0.05" solver="rk4"
      step="0.01" output_step="0.01">
    <param name="dh" value=")") + kKr125 + R"("/>
    <block id="target" type="Ramp" slope="400" start_time="0.02"/>
    <block id="p" type="Fcn" expr="1.62 + u, 0, 1.91"/>
    <block id="R" type="Constant" value="[0 0 1; 0 1 0; -1 0 0]"/>
    <block id="ik" type="InverseKinematics" dh="dh" angles="deg" q0="[0 -90 90 0 0 0]"
           period="0.01" max_step="0.05"/>
    <connect from="target.out" to="p.in"/>
    <connect from="p.out" to="ik.p"/>
    <connect from="R.out" to="ik.R"/>
    <log signal="ik.q" name="q"/>
  </diagram>)";
  const tests::Run r = tests::run_text(xml);
  REQUIRE_FALSE(r.result.completed);
  REQUIRE(r.result.error.has_value());
  const std::string what = r.result.error->what();
  CAPTURE(what);
  CHECK(r.result.error->info().block == "ik");
  CHECK(r.result.error->info().block_type == "InverseKinematics");
  CHECK(r.result.error->info().t == doctest::Approx(0.03));  // 1.62 + 4 m: outside the reach
  CHECK(what.find("unreachable") != std::string::npos);
  CHECK(r.result.log.rows() >= 3);  // the rows before the failure are kept
}

TEST_CASE("JointMotor: rate limited to v_max (order 1 and 2), states, feedthrough") {
  const auto m1 = tests::make_block("JointMotor", {{"v_max", "[100 50]"}, {"angles", "deg"},
                                                    {"q0", "[10 20]"}});
  tests::BlockHarness h1(*m1);
  CHECK(h1.feeds_through("u", "qd"));
  CHECK_FALSE(h1.feeds_through("u", "q"));
  CHECK_NEAR(h1.eval("q"), tests::vec({10 * kDeg, 20 * kDeg}), tests::kRoundoff);
  h1.set("u", {0.5, 5.0});  // second axis above 50 deg/s: saturates
  CHECK_NEAR(h1.eval("qd"), tests::vec({0.5, 50 * kDeg}), tests::kRoundoff);
  CHECK_NEAR(h1.derivatives(), tests::vec({0.5, 50 * kDeg}), tests::kRoundoff);
  const auto m2 = tests::make_block("JointMotor", {{"order", "2"}, {"tau", "0.1"}, {"v_max", "1"},
                                                    {"gain", "2"}});
  tests::BlockHarness h2(*m2);
  CHECK_FALSE(h2.feeds_through("u", "qd"));
  h2.set("u", {3.0});
  h2.set_states(tests::vec({0.0, 0.2}));  // q, w
  CHECK_NEAR(h2.derivatives(), tests::vec({0.2, (1.0 - 0.2) / 0.1}), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("JointMotor", {{"order", "3"}}),
                       doctest::Contains("order 1 or 2"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("JointMotor", {{"v_max", "[1 0]"}}),
                       doctest::Contains("speed limits > 0"), engine::ParameterError);
}

TEST_CASE("PositionErrorCheck: error, norm and match flag") {
  const auto c = tests::make_block("PositionErrorCheck", {{"tol", "0.01"}});
  tests::BlockHarness h(*c);
  h.set("p_ref", {1.0, 2.0, 3.0}).set("p", {1.0, 2.0, 2.995});
  CHECK_NEAR(h.eval("e"), tests::vec({0, 0, 0.005}), tests::kRoundoff);
  CHECK(std::abs(h.eval_scalar("err") - 0.005) < 1e-12);
  CHECK(h.eval_scalar("match") == 1.0);
  h.set("p", {1.0, 2.0, 2.9});
  CHECK(h.eval_scalar("match") == 0.0);
}

TEST_CASE("every arm block's datasheet cites the KUKA chapter (K-number or Fig 2.14)") {
  const engine::Registry& reg = tests::registry();
  int arm = 0;
  for (const std::string& type : reg.types()) {
    const engine::BlockDoc& doc = reg.find(type)->doc;
    if (doc.category != "arm") continue;
    ++arm;
    CAPTURE(type);
    CHECK((doc.reference.find("K-") != std::string::npos ||
           doc.reference.find("Fig 2.14") != std::string::npos));
    CHECK(engine::format_doc(doc).find(doc.reference) != std::string::npos);
  }
  CHECK(arm == 16);
}

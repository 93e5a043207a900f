// Tests of the cubic and quintic trajectory generators (blocks/arm/polynomial.h,
// trajectory.h; SPEC 8.4, K-13..K-15): boundary conditions, K-14 against the K-15 linear solve
// on random data, velocity and acceleration against finite differences of position, the hold
// after t_f, parameters or inputs.

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <doctest/doctest.h>

#include "blocks/arm/polynomial.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

using blocks::arm::Boundary;

TEST_CASE("K-14 quintic coefficients equal the K-15 linear solve on random data") {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-2.0, 2.0), tfd(0.3, 5.0);
  for (int k = 0; k < 1000; ++k) {
    const Boundary b{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    const double tf = tfd(rng);
    Eigen::Matrix<double, 6, 6> M;  // K-15
    const double t2 = tf * tf, t3 = t2 * tf, t4 = t3 * tf, t5 = t4 * tf;
    M << 1, 0, 0, 0, 0, 0,                 //
        1, tf, t2, t3, t4, t5,             //
        0, 1, 0, 0, 0, 0,                  //
        0, 1, 2 * tf, 3 * t2, 4 * t3, 5 * t4,  //
        0, 0, 2, 0, 0, 0,                  //
        0, 0, 2, 6 * tf, 12 * t2, 20 * t3;
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << b.q0, b.qf, b.v0, b.vf, b.acc0, b.accf;
    const Eigen::Matrix<double, 6, 1> solve = M.fullPivLu().solve(rhs);
    const auto a = blocks::arm::quintic_coefficients(b, tf);
    // SPEC A.7 saw 1.5e-14 relative; the solve's conditioning grows with tf^5: 1e-9 relative
    // to the coefficient scale covers tf in [0.3, 5].
    const double scale = solve.cwiseAbs().maxCoeff();
    for (int i = 0; i < 6; ++i) CHECK(std::abs(a[i] - solve[i]) <= 1e-9 * scale);
  }
}

TEST_CASE("K-13, K-14: boundary conditions hold exactly (to rounding) at 0 and tf") {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-2.0, 2.0), tfd(0.5, 4.0);
  for (int k = 0; k < 200; ++k) {
    const Boundary b{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    const double tf = tfd(rng);
    const auto qa = blocks::arm::quintic_coefficients(b, tf);
    // The end points themselves: tau = 0 and tau = tf exactly give K-14's boundary values.
    const auto s0 = blocks::arm::evaluate(qa, tf, 0.0);
    const auto sf = blocks::arm::evaluate(qa, tf, tf);
    CHECK(std::abs(s0.q - b.q0) < 1e-12);
    CHECK(std::abs(s0.qd - b.v0) < 1e-12);
    CHECK(std::abs(s0.qdd - b.acc0) < 1e-12);
    CHECK(std::abs(sf.q - b.qf) < 1e-11);
    CHECK(std::abs(sf.qd - b.vf) < 1e-10);
    CHECK(std::abs(sf.qdd - b.accf) < 1e-9);
    // Cubic K-13 (v0 = vf = 0 as printed): a1 = 0, a2 = 3 dq/tf^2, a3 = -2 dq/tf^3.
    const Boundary c{b.q0, b.qf};
    const auto ca = blocks::arm::cubic_coefficients(c, tf);
    const double dq = b.qf - b.q0;
    CHECK(ca[1] == 0.0);
    CHECK(std::abs(ca[2] - 3 * dq / (tf * tf)) < 1e-14 * (1 + std::abs(ca[2])));
    CHECK(std::abs(ca[3] + 2 * dq / (tf * tf * tf)) < 1e-14 * (1 + std::abs(ca[3])));
    const auto cf = blocks::arm::evaluate(ca, tf, tf);
    CHECK(std::abs(cf.q - b.qf) < 1e-12);
    CHECK(std::abs(cf.qd) < 1e-12);
    // With end velocities the cubic's end points carry them: v0 at 0, vf at tf exactly.
    const Boundary cv{b.q0, b.qf, b.v0, b.vf};
    const auto cva = blocks::arm::cubic_coefficients(cv, tf);
    CHECK(std::abs(blocks::arm::evaluate(cva, tf, 0.0).qd - b.v0) < 1e-12);
    CHECK(std::abs(blocks::arm::evaluate(cva, tf, tf).qd - b.vf) < 1e-10);
    CHECK(std::abs(blocks::arm::evaluate(cva, tf, tf).q - b.qf) < 1e-11);
    // Before 0: q0 held at rest.
    const auto before = blocks::arm::evaluate(qa, tf, -1e-12);
    CHECK(before.q == qa[0]);
    CHECK(before.qd == 0.0);
    CHECK(before.qdd == 0.0);
    // After tf: the end value held, zero rate.
    const auto after = blocks::arm::evaluate(ca, tf, tf + 1.0);
    CHECK(std::abs(after.q - b.qf) < 1e-12);
    CHECK(after.qd == 0.0);
    CHECK(after.qdd == 0.0);
  }
}

TEST_CASE("CubicTrajectory block: velocity and acceleration equal finite differences") {
  const auto blk = tests::make_block(
      "CubicTrajectory", {{"q0", "[0.1 -0.4 2]"}, {"qf", "[1.2 0.3 -1]"}, {"tf", "2"}, {"t0", "0.5"}});
  tests::BlockHarness h(*blk);
  CHECK(h.input_names().empty());
  CHECK(h.output_shape("q") == engine::Shape::vector(3));
  auto at = [&](double t, const char* out) { return h.set_time(t).eval(out); };
  for (double t : {0.6, 1.0, 1.5, 2.2, 2.45}) {
    const double dt = 1e-5;  // central difference, error O(dt^2 q''') ~ 1e-10
    CHECK_NEAR(at(t, "qd"), (at(t + dt, "q") - at(t - dt, "q")) / (2 * dt), tests::kFiniteDiff);
    CHECK_NEAR(at(t, "qdd"), (at(t + dt, "qd") - at(t - dt, "qd")) / (2 * dt), tests::kFiniteDiff);
  }
  CHECK_NEAR(at(0.2, "q"), tests::vec({0.1, -0.4, 2}), tests::kExact);   // before t0: q0
  CHECK_NEAR(at(3.0, "q"), tests::vec({1.2, 0.3, -1}), tests::kRoundoff);  // held after t0+tf
  CHECK_NEAR(at(3.0, "qd"), tests::vec({0, 0, 0}), tests::kExact);
  CHECK_NEAR(at(1.5, "q"), tests::vec({0.65, -0.05, 0.5}), tests::kRoundoff);  // midpoint
}

TEST_CASE("QuinticTrajectory block: boundary values from inputs (ports), checks") {
  const auto blk = tests::make_block("QuinticTrajectory", {{"ports", "q0 qf tf"}, {"v0", "0.5"}});
  tests::BlockHarness h(*blk);
  CHECK(h.input_names() == std::vector<std::string>{"q0", "qf", "tf"});
  CHECK(h.feeds_through("qf", "q"));
  h.set("q0", {0.0, 1.0}).set("qf", {2.0, -1.0}).set("tf", 2.0);
  CHECK(h.output_shape("q") == engine::Shape::vector(2));
  const double dt = 1e-5;
  CHECK_NEAR(h.set_time(dt).eval("qd"), tests::vec({0.5, 0.5}), tests::Tol{1e-4, 0});
  CHECK_NEAR(h.set_time(2.0).eval("q"), tests::vec({2.0, -1.0}), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("CubicTrajectory", {{"q0", "0"}, {"qf", "1"}, {"tf", "0"}}),
                       doctest::Contains("tf > 0"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(
      tests::make_block("CubicTrajectory", {{"q0", "0"}, {"qf", "1"}, {"tf", "1"}, {"ports", "a0"}}),
      doctest::Contains("unknown boundary value 'a0'"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(
      tests::make_block("QuinticTrajectory", {{"q0", "[0 1]"}, {"qf", "[1 2 3]"}, {"tf", "1"}}),
      doctest::Contains("expected 2 values"), engine::ParameterError);
}

TEST_CASE("QuinticTrajectory, CubicTrajectory blocks: the boundary rates at exactly t0 and t0 + tf") {
  // K-14 with nonzero end velocities and accelerations: at t = t0 and t = t0 + tf themselves
  // the block outputs v0, acc0 and vf, accf (the polynomial's end points); it holds q with
  // zero rates only outside [t0, t0 + tf]. Tolerances: the rates are sums of a0..a5 terms of
  // size up to ~30 |dq| / tf^2, evaluated in double: 1e-12 absolute covers their rounding.
  const auto q = tests::make_block(
      "QuinticTrajectory", {{"q0", "0.2"}, {"qf", "1.4"}, {"tf", "1.5"}, {"t0", "0.25"},
                            {"v0", "0.3"}, {"vf", "-0.7"}, {"a0", "0.9"}, {"af", "-1.1"}});
  tests::BlockHarness h(*q);
  CHECK_NEAR(h.set_time(0.25).eval_scalar("q"), 0.2, tests::Tol{1e-12, 0});
  CHECK_NEAR(h.set_time(0.25).eval_scalar("qd"), 0.3, tests::Tol{1e-12, 0});
  CHECK_NEAR(h.set_time(0.25).eval_scalar("qdd"), 0.9, tests::Tol{1e-12, 0});
  CHECK_NEAR(h.set_time(1.75).eval_scalar("q"), 1.4, tests::Tol{1e-12, 0});
  CHECK_NEAR(h.set_time(1.75).eval_scalar("qd"), -0.7, tests::Tol{1e-12, 0});
  CHECK_NEAR(h.set_time(1.75).eval_scalar("qdd"), -1.1, tests::Tol{1e-11, 0});
  CHECK(h.set_time(1.75 + 1e-9).eval_scalar("qd") == 0.0);  // just outside: held at rest
  CHECK(h.set_time(0.25 - 1e-9).eval_scalar("qdd") == 0.0);
  const auto c = tests::make_block("CubicTrajectory", {{"q0", "1"}, {"qf", "3"}, {"tf", "2"}});
  tests::BlockHarness hc(*c);
  // K-13 (v0 = vf = 0): qdd(0) = 2 a2 = 6 dq / tf^2 = 3, qdd(tf) = 2 a2 + 6 a3 tf = -3.
  CHECK_NEAR(hc.set_time(0.0).eval_scalar("qdd"), 3.0, tests::Tol{1e-12, 0});
  CHECK_NEAR(hc.set_time(2.0).eval_scalar("qdd"), -3.0, tests::Tol{1e-12, 0});
}

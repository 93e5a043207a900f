// Tests of the Euler-angle conventions of Doc B (blocks/arm/euler.h, euler_blocks.h; SPEC 8.3,
// K-10..K-12): closed forms against products of elementary rotations written out here, round
// trips, singular cases, alternative triples, and errata EK-9, EK-10, EK-11, EK-14 (each
// printed form computed here and shown to differ where it matters).

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include "blocks/arm/euler.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

namespace {

using blocks::arm::EulerConvention;
using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

// Intrinsic rotations, post-multiplied (SPEC 8.3), written out independently of the library.
Matrix3d product(EulerConvention c, const Vector3d& q) {
  switch (c) {
    case EulerConvention::kRYR: return Rz(q[0]) * Rx(q[1]) * Rz(q[2]);
    case EulerConvention::kRPY: return Rz(q[0]) * Ry(q[1]) * Rx(q[2]);
    case EulerConvention::kRPR: return Rz(q[0]) * Ry(q[1]) * Rz(q[2]);
  }
  return Matrix3d::Identity();
}

const EulerConvention kAll[] = {EulerConvention::kRYR, EulerConvention::kRPY,
                                EulerConvention::kRPR};

// Random triple in the convention's range, middle angle at least 0.05 rad from a singularity.
Vector3d random_triple(EulerConvention c, std::mt19937& rng) {
  std::uniform_real_distribution<double> outer(-kPi + 1e-9, kPi);
  const double m = 0.05;
  std::uniform_real_distribution<double> mid = c == EulerConvention::kRPY
                                                   ? std::uniform_real_distribution<double>(-kPi / 2 + m, kPi / 2 - m)
                                                   : std::uniform_real_distribution<double>(m, kPi - m);
  return {outer(rng), mid(rng), outer(rng)};
}

double max_diff(const Matrix3d& a, const Matrix3d& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("K-10, K-11, K-12: closed forms equal the products of elementary rotations") {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (EulerConvention c : kAll)
    for (int k = 0; k < 200; ++k) {
      const Vector3d q(u(rng), u(rng), u(rng));
      CHECK_NEAR(blocks::arm::euler_to_rotation(c, q), product(c, q), tests::kRoundoff);
    }
}

TEST_CASE("Euler round trips on random angles away from singularities, <= 1e-12 (all three)") {
  std::mt19937 rng(11);
  for (EulerConvention c : kAll) {
    CAPTURE(blocks::arm::euler_name(c));
    for (int k = 0; k < 2000; ++k) {
      const Vector3d q = random_triple(c, rng);
      const Matrix3d R = blocks::arm::euler_to_rotation(c, q);
      const auto e = blocks::arm::rotation_to_euler(c, R);
      CHECK(e.singular == 0);
      // Angles back to within 1e-12 rad (atan2 of O(1) entries away from the singularity:
      // conditioning <= 1/0.05, i.e. a few 1e-14).
      REQUIRE_NEAR(e.angles, q, tests::Tol{1e-12, 0});
      CHECK_NEAR(blocks::arm::euler_to_rotation(c, e.angles), R, tests::Tol{1e-12, 0});
    }
  }
}

TEST_CASE("Euler alternative triples give the same matrix (EK-14 RYR, EK-9 RPY corrected, RPR)") {
  std::mt19937 rng(12);
  for (EulerConvention c : kAll) {
    CAPTURE(blocks::arm::euler_name(c));
    for (int k = 0; k < 500; ++k) {
      const Vector3d q = random_triple(c, rng);
      const Matrix3d R = product(c, q);
      const auto e = blocks::arm::rotation_to_euler(c, R);
      CHECK_NEAR(product(c, e.alternative), R, tests::kRoundoff);
      CHECK(e.alternative.cwiseAbs().maxCoeff() <= kPi);
      CHECK((e.alternative - e.angles).cwiseAbs().maxCoeff() > 0.05);  // really another triple
    }
  }
}

TEST_CASE("EK-9: the printed RPY triple (phi-90, -theta, phit+90) is a different matrix") {
  std::mt19937 rng(9);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Vector3d q = random_triple(EulerConvention::kRPY, rng);
    const Vector3d printed(q[0] - kPi / 2, -q[1], q[2] + kPi / 2);
    worst = std::max(worst, max_diff(product(EulerConvention::kRPY, printed),
                                     product(EulerConvention::kRPY, q)));
    // The corrected triple (phi+180, 180-theta, phit+180) is the block's alternative.
    const auto e = blocks::arm::rotation_to_euler(EulerConvention::kRPY,
                                                  product(EulerConvention::kRPY, q));
    const Vector3d corrected(blocks::arm::wrap_pi(q[0] + kPi), blocks::arm::wrap_pi(kPi - q[1]),
                             blocks::arm::wrap_pi(q[2] + kPi));
    CHECK_NEAR(e.alternative, corrected, tests::Tol{1e-12, 0});
  }
  CHECK(worst > 1.0);  // SPEC A.7: max element difference 1.57
}

TEST_CASE("EK-10: RPR is R_z R_y' R_z'' (not the printed R_RYR label's z-x-z)") {
  const Vector3d q(0.4, 1.1, -0.7);
  const auto blk = tests::make_block("EulerToRotation", {{"convention", "rpr"}});
  tests::BlockHarness h(*blk);
  h.set("angles", Eigen::MatrixXd(q));
  const Matrix3d got = h.eval("R").reshaped(3, 3);
  CHECK_NEAR(got, Matrix3d(Rz(q[0]) * Ry(q[1]) * Rz(q[2])), tests::kRoundoff);
  CHECK(max_diff(got, Rz(q[0]) * Rx(q[1]) * Rz(q[2])) > 0.1);  // the printed label's reading
}

TEST_CASE("EK-11: RPR at lam = 180 deg has (3,3) = -1, the printed +1 is not a rotation") {
  const double v = 0.8, s = -0.3;
  Matrix3d printed;  // SPEC 8.3 K-12 lam = 180 as printed, (3,3) = +1
  printed << -std::cos(v - s), -std::sin(v - s), 0, -std::sin(v - s), std::cos(v - s), 0, 0, 0, 1;
  const Matrix3d truth = Rz(v) * Ry(kPi) * Rz(s);
  const Matrix3d block = blocks::arm::euler_to_rotation(EulerConvention::kRPR, {v, kPi, s});
  CHECK(std::abs(printed.determinant() + 1.0) < 1e-12);   // det -1: a reflection
  CHECK(std::abs(printed(2, 2) - truth(2, 2)) > 1.99);      // off by 2.0 in (3,3)
  CHECK_NEAR(block, truth, tests::kRoundoff);
  Matrix3d corrected = printed;
  corrected(2, 2) = -1.0;
  CHECK_NEAR(corrected, truth, tests::kRoundoff);
}

TEST_CASE("EK-14: RYR (alpha+180, -beta, gamma+180) is the same matrix, (alpha, -beta, gamma) is not") {
  std::mt19937 rng(14);
  for (int k = 0; k < 100; ++k) {
    const Vector3d q = random_triple(EulerConvention::kRYR, rng);
    const Matrix3d R = product(EulerConvention::kRYR, q);
    const Vector3d alt = blocks::arm::alternative_triple(EulerConvention::kRYR, q);
    CHECK_NEAR(alt, Vector3d(blocks::arm::wrap_pi(q[0] + kPi), -q[1], blocks::arm::wrap_pi(q[2] + kPi)),
               tests::kRoundoff);
    CHECK_NEAR(product(EulerConvention::kRYR, alt), R, tests::kRoundoff);
    // The loose wording "for -beta" alone is a different rotation.
    CHECK(max_diff(product(EulerConvention::kRYR, Vector3d(q[0], -q[1], q[2])), R) > 1e-3);
  }
}

TEST_CASE("Euler singular cases: the matrix is reproduced and the flag says sum or difference") {
  struct Case {
    EulerConvention c;
    double mid;
    int flag;
  };
  const Case cases[] = {{EulerConvention::kRYR, 0.0, +1},       {EulerConvention::kRYR, kPi, -1},
                        {EulerConvention::kRPY, -kPi / 2, +1},  {EulerConvention::kRPY, kPi / 2, -1},
                        {EulerConvention::kRPR, 0.0, +1},       {EulerConvention::kRPR, kPi, -1}};
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const Case& cs : cases) {
    CAPTURE(blocks::arm::euler_name(cs.c));
    CAPTURE(cs.mid);
    for (int k = 0; k < 50; ++k) {
      const Vector3d q(u(rng), cs.mid, u(rng));
      const Matrix3d R = product(cs.c, q);
      const auto e = blocks::arm::rotation_to_euler(cs.c, R);
      CHECK(e.singular == cs.flag);
      CHECK(e.angles[2] == 0.0);  // the last angle picked 0, the first carries the combination
      CHECK_NEAR(product(cs.c, e.angles), R, tests::kRoundoff);
      // The determined combination (EK-12, EK-13): RYR b=0 a+g, b=pi a-g; RPY th=+90 phit-phi,
      // th=-90 phit+phi; RPR lam=0 v+s, lam=pi v-s.
      const double want = cs.c == EulerConvention::kRPY ? (cs.flag > 0 ? q[0] + q[2] : q[0] - q[2])
                                                        : (cs.flag > 0 ? q[0] + q[2] : q[0] - q[2]);
      CHECK(std::abs(blocks::arm::wrap_pi(e.angles[0] - want)) < 1e-12);
    }
  }
}

TEST_CASE("RotationToEuler block: ports, flag, feedthrough, bad convention") {
  const auto blk = tests::make_block("RotationToEuler", {{"convention", "rpy"}});
  tests::BlockHarness h(*blk);
  CHECK(h.output_names() == std::vector<std::string>{"angles", "alt", "singular"});
  CHECK(h.feeds_through("R", "angles"));
  h.set("R", Eigen::MatrixXd(product(EulerConvention::kRPY, {0.3, kPi / 2, 0.5})));
  CHECK(h.eval_scalar("singular") == -1.0);
  h.set("R", Eigen::MatrixXd(product(EulerConvention::kRPY, {0.3, 0.2, 0.5})));
  CHECK(h.eval_scalar("singular") == 0.0);
  CHECK_NEAR(h.eval("angles"), tests::vec({0.3, 0.2, 0.5}), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("EulerToRotation", {{"convention", "xyz"}}),
                       doctest::Contains("expected convention 'ryr'"), std::invalid_argument);
}

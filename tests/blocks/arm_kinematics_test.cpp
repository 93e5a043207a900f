// Tests of the arm library's transforms and DH chains (blocks/arm/kinematics.h, transforms.h,
// dh_chain.h; SPEC 8.1, 8.2, 8.6): K-3..K-9 against products written out here, the FK check
// values of SPEC 8.6, errata EK-6 and EK-7 (the printed forms computed here and shown to
// differ), the Jacobian against finite differences, and the blocks through their XML factory.

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include "blocks/arm/kinematics.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

using blocks::arm::DhTable;
using blocks::arm::Joint;
using Eigen::Matrix4d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// SPEC 8.6, provisional KR 125 table in the XML form (angles in degrees, lengths in m).
const char* kKr125 =
    "[0.410 -90 0.865 0 -1 -185 185; 1.000 0 0 0 1 -130 3; 0.045 90 0 -90 1 -120 148;"
    " 0 -90 -1.000 0 1 -350 350; 0 90 0 0 1 -120 120; 0 180 -0.210 180 1 -350 350]";

DhTable kr125() {
  const double r[6][7] = {{0.410, -90, 0.865, 0, -1, -185, 185}, {1.000, 0, 0, 0, 1, -130, 3},
                          {0.045, 90, 0, -90, 1, -120, 148},     {0, -90, -1.000, 0, 1, -350, 350},
                          {0, 90, 0, 0, 1, -120, 120},           {0, 180, -0.210, 180, 1, -350, 350}};
  DhTable t(6);
  for (int j = 0; j < 6; ++j)
    t[j] = Joint{r[j][0], r[j][1] * kDeg, r[j][2], r[j][3] * kDeg, r[j][4], r[j][5] * kDeg,
                 r[j][6] * kDeg};
  return t;
}

// Elementary transforms written out here (K-7, T(a) with last entry 1), independent of the
// library's.
Matrix4d Tz_rot(double t) {
  Matrix4d T = Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}
Matrix4d Tx_rot(double t) {
  Matrix4d T = Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return T;
}
Matrix4d Tz_move(double b) {
  Matrix4d T = Matrix4d::Identity();
  T(2, 3) = b;
  return T;
}
Matrix4d Tx_move(double a) {
  Matrix4d T = Matrix4d::Identity();
  T(0, 3) = a;
  return T;
}

Eigen::VectorXd deg(std::initializer_list<double> v) { return tests::vec(v) * kDeg; }

std::unique_ptr<engine::Block> kr125_chain(engine::Attributes::Raw extra = {}) {
  engine::Attributes::Raw raw = {{"dh", kKr125}, {"angles", "deg"}};
  raw.insert(raw.end(), extra.begin(), extra.end());
  return tests::make_block("DhChain", raw);
}

}  // namespace

TEST_CASE("K-3, K-4: make_transform and its inverse by K-4 invert a rigid transform") {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d k(0.3, -1.2, 2.0);
  const Matrix4d T = blocks::arm::make_transform(R, k);
  CHECK_NEAR(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), R, tests::kExact);
  CHECK_NEAR(T.row(3), Eigen::RowVector4d(0, 0, 0, 1), tests::kExact);
  // K-2: p = k + R p' equals T [p'; 1] (EK-2: the homogeneous 1 is needed).
  const Eigen::Vector3d pp(0.1, 0.2, -0.4);
  CHECK_NEAR((T * pp.homogeneous()).head<3>(), k + R * pp, tests::kRoundoff);
  // K-4 against the general inverse (rounding only: both are O(1) well-conditioned).
  CHECK_NEAR(blocks::arm::invert_transform(T), Matrix4d(T.inverse()), tests::kRoundoff);
  CHECK_NEAR(blocks::arm::invert_transform(T) * T, Matrix4d::Identity(), tests::kRoundoff);
}

TEST_CASE("K-5: the cuboid's columns are P_0..P_7 of Doc B Fig 2.3") {
  const auto P = blocks::arm::cuboid(0.3, 0.2, 0.1);
  CHECK_NEAR(P.col(0), Eigen::Vector4d(0, 0, 0, 1), tests::kExact);
  CHECK_NEAR(P.col(1), Eigen::Vector4d(0, 0.2, 0, 1), tests::kExact);   // P_1 = [0 b 0 1]
  CHECK_NEAR(P.col(2), Eigen::Vector4d(0.3, 0.2, 0, 1), tests::kExact); // P_2 = [a b 0 1]
  CHECK_NEAR(P.col(6), Eigen::Vector4d(0.3, 0.2, 0.1, 1), tests::kExact);
  // The block: a 4 x 8 constant; ApplyTransform moves every corner by T (K-5).
  const auto src = tests::make_block("CuboidSource", {{"a", "0.3"}, {"b", "0.2"}, {"c", "0.1"}});
  tests::BlockHarness hs(*src);
  CHECK(hs.output_shape("out") == engine::Shape::matrix(4, 8));
  CHECK_NEAR(hs.eval("out").reshaped(4, 8), Eigen::MatrixXd(P), tests::kExact);
  const auto app = tests::make_block("ApplyTransform", {});
  tests::BlockHarness ha(*app);
  const Matrix4d T = Tz_rot(0.4) * Tx_move(1.0);
  ha.set("T", Eigen::MatrixXd(T)).set("in", Eigen::MatrixXd(P));
  CHECK(ha.output_shape("out") == engine::Shape::matrix(4, 8));
  CHECK_NEAR(ha.eval("out").reshaped(4, 8), Eigen::MatrixXd(T * P), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("CuboidSource", {{"a", "0"}}),
                       doctest::Contains("edge length a > 0"), engine::ParameterError);
}

TEST_CASE("K-8: dh_link equals the product T(theta) T(b) T(a) T(alpha) written out here") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const double a = u(rng), al = u(rng), d = u(rng), th = u(rng);
    CHECK_NEAR(blocks::arm::dh_link(a, al, d, th), Tz_rot(th) * Tz_move(d) * Tx_move(a) * Tx_rot(al),
               tests::kRoundoff);
  }
}

TEST_CASE("EK-7: the printed K-8 (+cos th sin al in element (2,3)) is wrong, the block is not") {
  const double a = 0.41, al = -1.25, d = 0.865, th = 0.6;
  Matrix4d printed = blocks::arm::dh_link(a, al, d, th);
  printed(1, 2) = std::cos(th) * std::sin(al);  // the printed sign
  const Matrix4d product = Tz_rot(th) * Tz_move(d) * Tx_move(a) * Tx_rot(al);
  // The printed matrix differs from the product by 2 sin(al) cos(th) in (2,3) only (SPEC A.7).
  Matrix4d diff = printed - product;
  CHECK(std::abs(diff(1, 2) - 2.0 * std::sin(al) * std::cos(th)) < 1e-12);
  diff(1, 2) = 0.0;
  CHECK(diff.cwiseAbs().maxCoeff() < 1e-12);
  CHECK(std::abs(2.0 * std::sin(al) * std::cos(th)) > 1.0);  // a difference that matters
  // The block's link transform is the product (corrected reading).
  const auto chain = tests::make_block("DhChain", {{"dh", "[0.41 -1.25 0.865 0 1]"}});
  tests::BlockHarness h(*chain);
  h.set("q", th);
  CHECK_NEAR(h.eval("T").reshaped(4, 4), Eigen::MatrixXd(product), tests::kRoundoff);
  CHECK_FALSE(tests::near(h.eval("T").reshaped(4, 4), Eigen::MatrixXd(printed), {1e-3, 0}).ok);
}

TEST_CASE("EK-6: the printed T(a) (last diagonal entry 0) loses row 4 and the offset b") {
  const double a = 1.0, al = 0.4, d = 0.865, th = 0.3;
  Matrix4d Ta_printed = Tx_move(a);
  Ta_printed(3, 3) = 0.0;  // as printed
  const Matrix4d printed = Tz_rot(th) * Tz_move(d) * Ta_printed * Tx_rot(al);
  const Matrix4d corrected = blocks::arm::dh_link(a, al, d, th);
  CHECK(printed.row(3).cwiseAbs().maxCoeff() == 0.0);  // no longer homogeneous
  CHECK(printed(2, 3) == 0.0);                          // b_i = d vanished from the result
  CHECK(std::abs(corrected(2, 3) - d) < 1e-15);         // the block keeps it
  CHECK_NEAR(blocks::arm::trans_x(a), Tx_move(a), tests::kExact);
  CHECK_NEAR(corrected, Tz_rot(th) * Tz_move(d) * Tx_move(a) * Tx_rot(al), tests::kRoundoff);
}

TEST_CASE("SPEC 8.6: KR 125 flange at A = 0 and A = (0,-90,90,0,0,0), rotation [[0,0,1],[0,1,0],[-1,0,0]]") {
  const auto chain = kr125_chain();
  tests::BlockHarness h(*chain);
  Eigen::Matrix3d R_want;
  R_want << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  h.set("q", deg({0, 0, 0, 0, 0, 0}));
  // Rounding of a 6-link product of O(1) numbers: kRoundoff (1e-12 m) is ample.
  CHECK_NEAR(h.eval("p"), tests::vec({2.620, 0.0, 0.910}), tests::kRoundoff);
  CHECK_NEAR(h.eval("R").reshaped(3, 3), Eigen::MatrixXd(R_want), tests::kRoundoff);
  h.set("q", deg({0, -90, 90, 0, 0, 0}));
  CHECK_NEAR(h.eval("p"), tests::vec({1.620, 0.0, 1.910}), tests::kRoundoff);
  CHECK_NEAR(h.eval("R").reshaped(3, 3), Eigen::MatrixXd(R_want), tests::kRoundoff);
  // T carries the same: [R p; 0 0 0 1].
  const Eigen::MatrixXd T = h.eval("T").reshaped(4, 4);
  CHECK_NEAR(T.topRightCorner(3, 1), tests::vec({1.620, 0.0, 1.910}), tests::kRoundoff);
  CHECK_NEAR(T.row(3), Eigen::RowVector4d(0, 0, 0, 1), tests::kExact);
}

TEST_CASE("K-9, K-6: link frames are the running product, ^i_nT from the links") {
  const auto chain = kr125_chain({{"frames", "true"}, {"links", "true"}, {"jacobian", "true"}});
  tests::BlockHarness h(*chain);
  CHECK(h.output_names() ==
        std::vector<std::string>{"T", "p", "R", "frames", "links", "J"});
  CHECK(h.feeds_through("q", "T"));
  const Eigen::VectorXd q = deg({10, -70, 80, 20, 30, -40});
  h.set("q", q);
  CHECK(h.output_shape("frames") == engine::Shape::matrix(4, 24));
  CHECK(h.output_shape("J") == engine::Shape::matrix(6, 6));
  const Eigen::MatrixXd frames = h.eval("frames").reshaped(4, 24);
  const Eigen::MatrixXd links = h.eval("links").reshaped(4, 24);
  const DhTable t = kr125();
  Matrix4d run = Matrix4d::Identity();
  for (int j = 0; j < 6; ++j) {
    const Joint& J = t[j];
    const Matrix4d L = Tz_rot(J.direction * q[j] + J.theta_off) * Tz_move(J.d) * Tx_move(J.a) *
                       Tx_rot(J.alpha);
    CHECK_NEAR(links.block(0, 4 * j, 4, 4), Eigen::MatrixXd(L), tests::kRoundoff);
    run = run * L;
    CHECK_NEAR(frames.block(0, 4 * j, 4, 4), Eigen::MatrixXd(run), tests::kRoundoff);
  }
  CHECK_NEAR(h.eval("T").reshaped(4, 4), Eigen::MatrixXd(run), tests::kRoundoff);
  // RelativeTransform: ^2_5T = ^2_3T ^3_4T ^4_5T = (^0_2T)^-1 ^0_5T (K-6, EK-3).
  const auto rel = tests::make_block("RelativeTransform", {{"i", "2"}, {"n", "5"}});
  tests::BlockHarness hr(*rel);
  hr.set("links", links);
  const Matrix4d want = blocks::arm::invert_transform(Matrix4d(frames.block(0, 4, 4, 4))) *
                        Matrix4d(frames.block(0, 16, 4, 4));
  CHECK_NEAR(hr.eval("out").reshaped(4, 4), Eigen::MatrixXd(want), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("RelativeTransform", {{"i", "3"}, {"n", "3"}}),
                       doctest::Contains("0 <= i < n"), engine::ParameterError);
}

TEST_CASE("DhChain: the Jacobian equals central differences of the flange pose") {
  const DhTable t = kr125();
  std::mt19937 rng(42);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j)
      q[j] = std::uniform_real_distribution<double>(t[j].lower, t[j].upper)(rng);
    const blocks::arm::Jacobian J = blocks::arm::jacobian(t, q);
    const Matrix4d T = blocks::arm::forward(t, q);
    const double h = 1e-5;  // central differences: error O(h^2) ~ 1e-10 on O(1) values
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Matrix4d Tp = blocks::arm::forward(t, qp), Tm = blocks::arm::forward(t, qm);
      const Eigen::Vector3d dp = (Tp.topRightCorner<3, 1>() - Tm.topRightCorner<3, 1>()) / (2 * h);
      // Angular part: dR/dq R^T = [omega]x.
      const Eigen::Matrix3d W = (Tp.topLeftCorner<3, 3>() - Tm.topLeftCorner<3, 3>()) / (2 * h) *
                                T.topLeftCorner<3, 3>().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      CHECK_NEAR((Eigen::VectorXd(J.block<3, 1>(0, j))), Eigen::VectorXd(dp), tests::kFiniteDiff);
      CHECK_NEAR((Eigen::VectorXd(J.block<3, 1>(3, j))), Eigen::VectorXd(w), tests::kFiniteDiff);
    }
  }
}

TEST_CASE("DhChain: prismatic joints move d, direction flips the joint, bad tables are rejected") {
  // One prismatic joint along z: d = direction q + d0.
  const auto p = tests::make_block("DhChain", {{"dh", "[0.5 0 0.1 0 -1]"}, {"joints", "P"}});
  tests::BlockHarness h(*p);
  h.set("q", 0.3);
  CHECK_NEAR(h.eval("p"), tests::vec({0.5, 0.0, 0.1 - 0.3}), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("DhChain", {{"dh", "[1 0 0 0 2]"}}),
                       doctest::Contains("direction +1 or -1"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("DhChain", {{"dh", "[1 0 0]"}}),
                       doctest::Contains("7 columns"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("DhChain", {{"dh", "[1 0 0 0 1]"}, {"joints", "RX"}}),
                       doctest::Contains("one letter R (revolute) or P"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("DhChain", {{"dh", "[1 0 0 0 1 2 1]"}}),
                       doctest::Contains("lower <= upper"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("DhChain", {{"dh", "[1 0 0 0 1]"}, {"angles", "grad"}}),
                       doctest::Contains("'rad' or 'deg'"), engine::ParameterError);
}

TEST_CASE("CartesianPointStorage: taught configurations through FK (Fig 2.14)") {
  const auto s = tests::make_block("CartesianPointStorage", {{"dh", kKr125},
                                                             {"angles", "deg"},
                                                             {"q_start", "[0 0 0 0 0 0]"},
                                                             {"q_end", "[0 -90 90 0 0 0]"}});
  tests::BlockHarness h(*s);
  CHECK(h.input_names().empty());
  CHECK_NEAR(h.eval("p_start"), tests::vec({2.620, 0.0, 0.910}), tests::kRoundoff);
  CHECK_NEAR(h.eval("p_end"), tests::vec({1.620, 0.0, 1.910}), tests::kRoundoff);
  CHECK_NEAR(h.eval("q_end"), deg({0, -90, 90, 0, 0, 0}), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("CartesianPointStorage", {{"dh", kKr125},
                                                                   {"q_start", "[0 0]"},
                                                                   {"q_end", "[0 0 0 0 0 0]"}}),
                       doctest::Contains("expected 6 joint values"), engine::ParameterError);
}

TEST_CASE("MakeTransform, SplitTransform, ComposeTransform, InvertTransform blocks") {
  const Matrix4d A = Tz_rot(0.3) * Tx_move(0.5) * Tx_rot(-0.2);
  const Matrix4d B = Tx_rot(1.1) * Tz_move(-0.7);
  const auto mk = tests::make_block("MakeTransform", {});
  tests::BlockHarness hm(*mk);
  hm.set("R", Eigen::MatrixXd(A.topLeftCorner<3, 3>())).set("k", Eigen::MatrixXd(A.topRightCorner<3, 1>()));
  CHECK_NEAR(hm.eval("T").reshaped(4, 4), Eigen::MatrixXd(A), tests::kExact);
  const auto sp = tests::make_block("SplitTransform", {});
  tests::BlockHarness hs(*sp);
  hs.set("T", Eigen::MatrixXd(A));
  CHECK_NEAR(hs.eval("k"), (Eigen::VectorXd(A.topRightCorner<3, 1>())), tests::kExact);
  const auto co = tests::make_block("ComposeTransform", {{"inputs", "3"}});
  tests::BlockHarness hc(*co);
  hc.set("in1", Eigen::MatrixXd(A)).set("in2", Eigen::MatrixXd(B)).set("in3", Eigen::MatrixXd(A));
  CHECK_NEAR(hc.eval("out").reshaped(4, 4), Eigen::MatrixXd(A * B * A), tests::kRoundoff);
  const auto inv = tests::make_block("InvertTransform", {});
  tests::BlockHarness hi(*inv);
  hi.set("in", Eigen::MatrixXd(A));
  CHECK_NEAR(hi.eval("out").reshaped(4, 4), Eigen::MatrixXd(A.inverse()), tests::kRoundoff);
}

TEST_CASE("DhChain: the datasheet example's alpha = -pi/2 is exact, not a truncated literal") {
  // The example's first row has alpha = -pi/2: the flange rotation at q = 0 is Rx(-pi/2), whose
  // element (1,1) is cos(alpha) = 6.1e-17 for the double nearest -pi/2; a literal truncated to
  // 8 digits (-1.5707963) gives 2.7e-8 there (3e-8 m of error per metre of lever). 1e-15
  // separates the two by seven orders of magnitude.
  const auto* e = tests::registry().find("DhChain");
  REQUIRE(e != nullptr);
  std::string example;
  for (const auto& p : e->doc.params)
    if (p.name == "dh") example = p.example;
  const auto blk = tests::make_block("DhChain", {{"dh", example}});
  tests::BlockHarness h(*blk);
  h.set("q", {0.0, 0.0});
  const Eigen::VectorXd T = h.eval("T");  // 4x4, column-major
  REQUIRE(T.size() == 16);
  CHECK(std::abs(T[1 + 4 * 1]) < 1e-15);        // (1,1) = cos(alpha)
  CHECK(std::abs(T[2 + 4 * 1] + 1.0) < 1e-15);  // (2,1) = sin(alpha) = -1
}

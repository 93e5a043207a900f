// The KUKA chapter's diagrams (diagrams/arm/): the Fig. 2.14 pipeline closed in simulation
// (E-2.7, Cartesian cubic through IK and the drives), the joint-space quintic for comparison
// (E-2.6) and the cuboid of Fig. 2.3 (E-2.2). Provisional KR 125 table (SPEC 8.6).

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include "blocks/arm/kinematics.h"
#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// SPEC 8.6 (as in the diagrams): a [m], alpha [deg], d [m], theta_off [deg], direction.
const double kTable[6][5] = {{0.410, -90, 0.865, 0, -1}, {1.000, 0, 0, 0, 1},
                             {0.045, 90, 0, -90, 1},     {0, -90, -1.000, 0, 1},
                             {0, 90, 0, 0, 1},           {0, 180, -0.210, 180, 1}};

blocks::arm::DhTable kr125() {
  blocks::arm::DhTable t(6);
  for (int j = 0; j < 6; ++j)
    t[j] = blocks::arm::Joint{kTable[j][0], kTable[j][1] * kDeg, kTable[j][2],
                              kTable[j][3] * kDeg, kTable[j][4]};
  return t;
}

Eigen::Vector3d fk_deg(std::initializer_list<double> a) {
  Eigen::VectorXd q(6);
  int j = 0;
  for (double v : a) q[j++] = v * kDeg;
  return blocks::arm::forward(kr125(), q).topRightCorner<3, 1>();
}

Eigen::MatrixXd columns(const tests::Run& r, const std::string& name, int n) {
  Eigen::MatrixXd m(r.result.log.rows(), n);
  for (int i = 0; i < n; ++i) m.col(i) = r.col(name + "[" + std::to_string(i + 1) + "]");
  return m;
}

const tests::Run& cartesian_run() {
  static const tests::Run r = tests::run_file("diagrams/arm/exp_2_7_cartesian_cubic.xml");
  return r;
}

}  // namespace

TEST_CASE("E-2.7 (Fig. 2.14): the planned Cartesian path is a straight line within 1e-9 m") {
  const tests::Run& r = cartesian_run();
  REQUIRE(r.result.completed);
  const Eigen::MatrixXd p_ref = columns(r, "p_ref", 3);
  // Point storage: FK of the taught configurations (computed here with kinematics.h on the
  // table as written in this test).
  const Eigen::Vector3d a = fk_deg({-20, -80, 100, 0, 40, 0}), b = fk_deg({25, -60, 70, 10, 50, -10});
  CHECK_NEAR(Eigen::VectorXd(p_ref.row(0).transpose()), Eigen::VectorXd(a), tests::kRoundoff);
  CHECK_NEAR(Eigen::VectorXd(p_ref.row(p_ref.rows() - 1).transpose()), Eigen::VectorXd(b),
             tests::kRoundoff);
  const Eigen::Vector3d u = (b - a).normalized();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < p_ref.rows(); ++i) {
    const Eigen::Vector3d d = p_ref.row(i).transpose() - a;
    worst = std::max(worst, (d - d.dot(u) * u).norm());  // distance from the line a-b
  }
  MESSAGE("planned path: max distance from the line " << worst << " m");
  CHECK(worst <= 1e-9);
  // The IK converged at every logged sample.
  CHECK(r.col("ik_status[1]").minCoeff() == 1.0);
  CHECK(r.col("ik_status[3]").maxCoeff() <= 1e-11);
}

TEST_CASE("E-2.7 (Fig. 2.14): the actual TCP follows within the drive-loop bound, final error < 1e-4 m") {
  // Bound. Each axis i: q' = Kp (q_c - q) (first-order motor behind a P loop, below its speed
  // limit), q_c the IK output held over the sample period T, q_r(t) the exact IK solution of
  // the planned point. With e = q_r - q:  e' = q_r' - Kp e + Kp (q_r - q_c), |q_r - q_c| <=
  // V_i T (V_i = max |q_r'|), e(0) = 0, so |e_i| <= V_i (1/Kp + T) (the closed-loop bandwidth
  // Kp sets the lag). The TCP moves by at most L_i per radian of axis i, L_i = sum_{k>=i}
  // (|a_k| + |d_k|) (the length of the chain beyond axis i), so
  //   |p - p_ref| <= (1/Kp + T) sum_i L_i V_i.
  // V_i from the logged command by difference quotients over the 0.01 s rows (each equals the
  // derivative somewhere in its interval, so the maximum is approached from below): x 1.1.
  const tests::Run& r = cartesian_run();
  REQUIRE(r.result.completed);
  const double Kp = 50.0, T = 0.001, dt = 0.01;
  const Eigen::MatrixXd q_ref = columns(r, "q_ref", 6);
  double bound = 0.0;
  const double v_max[6] = {100, 100, 100, 154, 167, 251};
  for (int i = 0; i < 6; ++i) {
    double L = 0.0;
    for (int k = i; k < 6; ++k) L += std::abs(kTable[k][0]) + std::abs(kTable[k][2]);
    double V = 0.0;
    for (Eigen::Index k = 1; k < q_ref.rows(); ++k)
      V = std::max(V, std::abs(q_ref(k, i) - q_ref(k - 1, i)) / dt);
    V *= 1.1;
    CHECK(Kp * V * (1.0 / Kp + T) < v_max[i] * kDeg);  // the speed limit never acts
    bound += (1.0 / Kp + T) * L * V;
  }
  const Eigen::VectorXd err = r.col("err");
  const Eigen::MatrixXd p = columns(r, "p", 3), p_ref = columns(r, "p_ref", 3);
  CHECK_NEAR(err, Eigen::VectorXd((p - p_ref).rowwise().norm()), tests::kRoundoff);
  MESSAGE("TCP tracking: max |p - p_ref| = " << err.maxCoeff() << " m, bound " << bound << " m");
  CHECK(err.maxCoeff() <= bound);
  CHECK(err.maxCoeff() > 1e-3);  // the bound is not vacuous: the lag is real
  CHECK(err[err.size() - 1] < 1e-4);
  CHECK(r.col("match")[err.size() - 1] == 1.0);
  const Eigen::Vector3d b = fk_deg({25, -60, 70, 10, 50, -10});
  CHECK((p.row(p.rows() - 1).transpose() - b).norm() < 1e-4);
}

TEST_CASE("E-2.6: the joint-space quintic leaves the straight line, the drives still arrive") {
  const tests::Run r = tests::run_file("diagrams/arm/exp_2_6_joint_quintic.xml");
  REQUIRE(r.result.completed);
  const Eigen::MatrixXd p_ref = columns(r, "p_ref", 3);
  const Eigen::Vector3d a = fk_deg({-20, -80, 100, 0, 40, 0}), b = fk_deg({25, -60, 70, 10, 50, -10});
  const Eigen::Vector3d u = (b - a).normalized();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < p_ref.rows(); ++i) {
    const Eigen::Vector3d d = p_ref.row(i).transpose() - a;
    worst = std::max(worst, (d - d.dot(u) * u).norm());
  }
  MESSAGE("joint-space plan: max distance from the line " << worst << " m");
  CHECK(worst > 0.05);
  // Quintic in joint space: the plan reaches q_end exactly, the drives within 1e-4 m.
  const Eigen::MatrixXd q_ref = columns(r, "q_ref", 6);
  Eigen::VectorXd q_end(6);
  q_end << 25, -60, 70, 10, 50, -10;
  CHECK_NEAR(Eigen::VectorXd(q_ref.row(q_ref.rows() - 1).transpose()), Eigen::VectorXd(q_end * kDeg),
             tests::kRoundoff);
  CHECK(r.col("err")[r.result.log.rows() - 1] < 1e-4);
}

TEST_CASE("E-2.2 (Fig. 2.3): the moved cuboid is T times the cuboid, T = [R_RPY k, 0 1]") {
  const tests::Run r = tests::run_file("diagrams/arm/exp_2_2_cuboid_transform.xml");
  REQUIRE(r.result.completed);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(0.4, 0.2, 0.1);
  Eigen::Matrix<double, 4, 8> Ps, Pn;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 8; ++j) {
      const std::string ix = "[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "]";
      Ps(i, j) = r.col("P_s" + ix)[0];
      Pn(i, j) = r.col("P_n" + ix)[0];
    }
  CHECK_NEAR(Eigen::MatrixXd(Pn), Eigen::MatrixXd(T * Ps), tests::kRoundoff);
  CHECK(Ps(0, 2) == 0.3);
  CHECK(Ps(1, 2) == 0.2);
  CHECK(Ps(2, 4) == 0.1);
}

TEST_CASE("Fig. 2.14 pipeline file runs on its own with its default parameters") {
  const tests::Run r = tests::run_file("diagrams/arm/fig_2_14_kuka_pipeline.xml");
  CHECK(r.result.completed);
}

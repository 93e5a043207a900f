// Tests of the resize kinematics at single states (blocks/cobot/wheel_geometry.h,
// resize_kinematics.h): wheel-operator derivatives, the SPEC A.8 vector, the two routes against
// each other, hand cases, the SPEC 2.9 guard and the chapter-5 facts of SPEC 6. Finite
// differences along s are in cobot_math_fd_test.cpp, the reference generators in
// cobot_references_test.cpp.
//
// Tolerances are local (the suite-wide tests/support/tolerances.h does not exist yet); each
// test states its tolerance and why. `near_report` checks |got - want| <= abs + rel |want|
// element-wise.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/references.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/cobot/wheel_geometry.h"

namespace {

using blocks::cobot::PathPoint;
using blocks::cobot::ResizePoint;
using blocks::cobot::WheelGeometry;
using blocks::cobot::WheelKinematics;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
const std::vector<double> kAlpha = {-kPi / 6.0, kPi / 2.0, 7.0 * kPi / 6.0};  // SPEC 5.1

struct Tol {
  double abs;
  double rel;
};
constexpr Tol kRoundoff{1e-12, 1e-12};  // closed-form algebra, a few dozen flops
constexpr Tol kFiniteDiff{1e-7, 1e-7};  // central differences, h ~ 1e-5
constexpr Tol kPrinted10{1e-9, 0.0};    // SPEC A.8 prints 10 decimals (rounding <= 5e-11)
constexpr Tol kPrinted5{5e-6, 0.0};     // half a unit in the 5th printed decimal
constexpr Tol kPrinted4{5e-5, 0.0};     // half a unit in the 4th printed decimal
constexpr Tol kExactTol{0.0, 0.0};      // the same operations on the same numbers

// "" when |got - want| <= tol element-wise, else a report with both values and the worst index.
template <class A, class B>
std::string near_report(const Eigen::MatrixBase<A>& got, const Eigen::MatrixBase<B>& want,
                        Tol tol) {
  if (got.rows() != want.rows() || got.cols() != want.cols()) {
    return "size mismatch";
  }
  double worst = -1.0;
  Eigen::Index wi = 0;
  bool ok = true;
  for (Eigen::Index j = 0; j < got.size(); ++j) {
    const double g = got.derived().reshaped()(j);
    const double w = want.derived().reshaped()(j);
    const double excess = std::abs(g - w) - (tol.abs + tol.rel * std::abs(w));
    if (!(excess <= 0.0)) {
      ok = false;
    }
    if (!(excess <= worst)) {
      worst = excess;
      wi = j;
    }
  }
  if (ok) {
    return "";
  }
  std::ostringstream out;
  out.precision(12);
  out << "got [" << got.derived().reshaped().transpose() << "] want ["
      << want.derived().reshaped().transpose() << "] worst index " << wi;
  return out.str();
}

std::string near_report(double got, double want, Tol tol) {
  return near_report(Eigen::Matrix<double, 1, 1>(got), Eigen::Matrix<double, 1, 1>(want), tol);
}

#define CHECK_NEAR(got, want, tol)                           \
  do {                                                       \
    const std::string report_ = near_report(got, want, tol); \
    CHECK_MESSAGE(report_.empty(), #got ": " << report_);    \
  } while (false)

Vector2d v2(double x, double y) {
  return Vector2d(x, y);
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> out;
  for (int j = 0; j < n; ++j) {
    out.push_back(a + (b - a) * j / (n - 1));
  }
  return out;
}

}  // namespace

// =============================================================================================
// Wheel operators: Jacobians and Hessians against finite differences of position()

namespace {

// Checks eval() of `g` at (R, E) against central differences of position().
void check_derivatives_by_fd(const WheelGeometry& g, const Vector3d& R, const Vector2d& E) {
  INFO(g.name() << " at R = [" << R.transpose() << "], E = [" << E.transpose() << "]");
  const blocks::cobot::WheelDerivatives w = g.eval(R, E);
  Eigen::Matrix<double, 5, 1> z;
  z << R, E;
  const auto r = [&](const Eigen::Matrix<double, 5, 1>& q) -> Vector2d {
    return g.position(q.head<3>(), q.tail<2>());
  };
  // Jacobian: h = 1e-5, truncation h^2 |r'''|/6 ~ 1e-10, rounding eps |r| / h ~ 1e-11.
  constexpr double h1 = 1e-5;
  Eigen::Matrix<double, 2, 5> J_fd;
  for (int j = 0; j < 5; ++j) {
    Eigen::Matrix<double, 5, 1> dz = Eigen::Matrix<double, 5, 1>::Zero();
    dz(j) = h1;
    J_fd.col(j) = (r(z + dz) - r(z - dz)) / (2.0 * h1);
  }
  // Hessian: second differences, h = 2e-4: truncation h^2 |r''''|/12 ~ 1e-8, rounding
  // 4 eps |r| / h^2 ~ 1e-8; kFiniteDiff (1e-7) leaves a factor ~10.
  constexpr double h2 = 2e-4;
  Eigen::Matrix<double, 5, 5> Hx_fd, Hy_fd;
  for (int a = 0; a < 5; ++a) {
    for (int b = 0; b < 5; ++b) {
      Eigen::Matrix<double, 5, 1> da = Eigen::Matrix<double, 5, 1>::Zero();
      Eigen::Matrix<double, 5, 1> db = Eigen::Matrix<double, 5, 1>::Zero();
      da(a) = h2;
      db(b) = h2;
      const Vector2d h =
          (r(z + da + db) - r(z + da - db) - r(z - da + db) + r(z - da - db)) / (4.0 * h2 * h2);
      Hx_fd(a, b) = h(0);
      Hy_fd(a, b) = h(1);
    }
  }
  const Eigen::Matrix3d Hx_RR = Hx_fd.topLeftCorner(3, 3);
  const Eigen::Matrix3d Hy_RR = Hy_fd.topLeftCorner(3, 3);
  const Eigen::Matrix<double, 2, 3> Hx_ER = Hx_fd.bottomLeftCorner(2, 3);  // rows E, cols R
  const Eigen::Matrix<double, 2, 3> Hy_ER = Hy_fd.bottomLeftCorner(2, 3);
  const Eigen::Matrix2d Hx_EE = Hx_fd.bottomRightCorner(2, 2);
  const Eigen::Matrix2d Hy_EE = Hy_fd.bottomRightCorner(2, 2);
  CHECK_NEAR(w.r, g.position(R, E), kRoundoff);
  CHECK_NEAR(w.J_R, J_fd.leftCols(3), kFiniteDiff);
  CHECK_NEAR(w.J_E, J_fd.rightCols(2), kFiniteDiff);
  CHECK_NEAR(w.H_xR, Hx_RR, kFiniteDiff);
  CHECK_NEAR(w.H_yR, Hy_RR, kFiniteDiff);
  CHECK_NEAR(w.H_xRE, Hx_ER, kFiniteDiff);
  CHECK_NEAR(w.H_yRE, Hy_ER, kFiniteDiff);
  CHECK_NEAR(w.H_xE, Hx_EE, kFiniteDiff);
  CHECK_NEAR(w.H_yE, Hy_EE, kFiniteDiff);
}

}  // namespace

TEST_CASE("PrototypeGeometry: J_i(R), J_i(E), Hessians (5.3)-(5.62) match FD of (5.1), (5.2)") {
  std::mt19937 rng(20080501);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const double l_u : {1.0, 0.7}) {
    const blocks::cobot::PrototypeGeometry g(l_u);
    for (int n = 0; n < 20; ++n) {
      check_derivatives_by_fd(g, Vector3d(0.5 * U(rng), 0.5 * U(rng), kPi * U(rng)),
                              Vector2d(0.2 + 0.1 * U(rng), kPi * U(rng)));
    }
  }
}

TEST_CASE("OffsetGeometry: hand-derived Jacobians and Hessians match FD of position()") {
  std::mt19937 rng(20080502);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const double l_u : {1.0, 0.7}) {
    const blocks::cobot::OffsetGeometry g(0.03, l_u);
    for (int n = 0; n < 20; ++n) {
      check_derivatives_by_fd(g, Vector3d(0.5 * U(rng), 0.5 * U(rng), kPi * U(rng)),
                              Vector2d(0.2 + 0.1 * U(rng), kPi * U(rng)));
    }
  }
}

TEST_CASE("OffsetGeometry with d = 0 equals PrototypeGeometry entry by entry") {
  const blocks::cobot::OffsetGeometry off(0.0, 0.8);
  const blocks::cobot::PrototypeGeometry pro(0.8);
  const Vector3d R(0.3, -0.2, 1.1);
  const Vector2d E(0.23, 2.0);
  const auto a = off.eval(R, E);
  const auto b = pro.eval(R, E);
  // Same formulas with d = 0: identical up to rounding.
  CHECK_NEAR(a.r, b.r, kRoundoff);
  CHECK_NEAR(a.J_R, b.J_R, kRoundoff);
  CHECK_NEAR(a.J_E, b.J_E, kRoundoff);
  CHECK_NEAR(a.H_xR, b.H_xR, kRoundoff);
  CHECK_NEAR(a.H_yR, b.H_yR, kRoundoff);
  CHECK_NEAR(a.H_xRE, b.H_xRE, kRoundoff);
  CHECK_NEAR(a.H_yRE, b.H_yRE, kRoundoff);
  CHECK_NEAR(a.H_xE, b.H_xE, kRoundoff);
  CHECK_NEAR(a.H_yE, b.H_yE, kRoundoff);
}

TEST_CASE("Wheel operators reject l_u <= 0") {
  CHECK_THROWS_AS(blocks::cobot::PrototypeGeometry(0.0), std::invalid_argument);
  CHECK_THROWS_AS(blocks::cobot::OffsetGeometry(0.03, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(blocks::cobot::closed_form({}, {}, 0.5, 0.0), std::invalid_argument);
}

// =============================================================================================
// SPEC A.8 unit-test vector

TEST_CASE("SPEC A.8 unit-test vector: helix c = 1, s = 1, wheel 1, forced resize, both routes") {
  // Printed with 10 decimals: tolerance kPrinted10 = 1e-9 (rounding of the print <= 5e-11).
  const double U = 0.5;
  const PathPoint p = blocks::cobot::helix_path(1.0, 0.464, 1.0);
  const ResizePoint e = blocks::cobot::forced_resize(1.0, {}, {}, -kPi / 6.0);
  CHECK_NEAR(p.R, Vector3d(0.2858362849, 0.3655046077, 0.9071079345), kPrinted10);
  CHECK_NEAR(p.T, Vector3d(-0.3315521297, 0.2592843620, 0.9071079345), kPrinted10);
  CHECK_NEAR(p.kN, Vector3d(-0.2351989021, -0.3007535676, 0), kPrinted10);
  CHECK_NEAR(e.E, v2(0.2672346822, -0.5235987756), kPrinted10);
  CHECK_NEAR(e.dE, v2(0.0145291141, 0), kPrinted10);
  CHECK_NEAR(e.ddE, v2(-0.0135064815, 0), kPrinted10);

  // J_i(R), J_i(E) exist only on the chapter-4 route (the closed form never forms them).
  const blocks::cobot::PrototypeGeometry g;
  const auto w = g.eval(p.R, e.E);
  Eigen::Matrix<double, 2, 3> J_R;
  J_R << 1, 0, -0.0999930746, 0, 1, 0.2478220338;
  Eigen::Matrix2d J_E;
  J_E << 0.9273573015, -0.0999930746, 0.3741770107, 0.2478220338;
  CHECK_NEAR(w.J_R, J_R, kPrinted10);
  CHECK_NEAR(w.J_E, J_E, kPrinted10);

  Eigen::Matrix<double, 2, 3> M_1R;  // M_R,1 (M_E is a <cmath> macro)
  M_1R << 0, 0, -0.2302377937, 0, 0, -0.0772308313;
  Eigen::Matrix2d M_1E;  // M_E,1
  M_1E << -0.3394189354, -0.2302377937, 0.8412131663, -0.0772308313;
  const double theta_dot = blocks::cobot::theta_dot(U, p);
  CHECK_NEAR(theta_dot, 0.4535539673, kPrinted10);  // S-66

  for (const bool closed : {false, true}) {
    INFO((closed ? "closed_form" : "chapter4_route"));
    const WheelKinematics k =
        closed ? blocks::cobot::closed_form(p, e, U) : blocks::cobot::chapter4_route(g, p, e, U);
    CHECK_NEAR(k.M_iR, M_1R, kPrinted10);
    CHECK_NEAR(k.M_iE, M_1E, kPrinted10);
    CHECK_NEAR(k.v, v2(-0.4087829610, 0.4895221557), kPrinted10);
    CHECK_NEAR(k.a, v2(-0.4615062222, -0.3636420002), kPrinted10);
    CHECK_NEAR(k.Q, 0.4067354501, kPrinted10);
    CHECK_NEAR(k.sigma, 1.5679925212, kPrinted10);
    CHECK_NEAR(k.d2s_dsi2, -0.0643463967, kPrinted10);
    CHECK_NEAR(k.t, v2(-0.6409686257, 0.7675670791), kPrinted10);
    CHECK_NEAR(k.kn, v2(-1.1083557396, -0.9255494073), kPrinted10);
    CHECK_NEAR(k.kappa, 1.4439855092, kPrinted10);
    CHECK_NEAR(k.u, 0.3188790720, kPrinted10);
    CHECK_NEAR(k.phi_dot, 0.4604567591, kPrinted10);
    CHECK_NEAR(blocks::cobot::body_rate(k.phi_dot, U, p), 0.0069027918, kPrinted10);  // S-67
    CHECK_NEAR(k.phi, 2.2665558712, kPrinted10);
    CHECK_NEAR(k.r, v2(0.5336583187, 0.4654976822), kPrinted10);
  }
}

// =============================================================================================
// The two routes against each other

namespace {

// The measure of both route-agreement tests: |got - want| / (|want| + 1e-3), as a norm for
// vectors and matrices.
template <class A, class B>
double rel(const A& got, const B& want) {
  return Eigen::Matrix<double, Eigen::Dynamic, 1>((got - want).reshaped()).norm() /
         (Eigen::Matrix<double, Eigen::Dynamic, 1>(want.reshaped()).norm() + 1e-3);
}
double rel1(double got, double want) { return std::abs(got - want) / (std::abs(want) + 1e-3); }

}  // namespace

TEST_CASE("chapter4_route(PrototypeGeometry) equals closed_form S-41..S-49 on random states") {
  // SPEC A.1: relative 1e-10 between routes. Errors are measured as |got - want| / (|want| +
  // 1e-3): states with |v_i| < 0.05 are skipped, so 1/|v_i|^4 amplifies rounding by < 1e6.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U1(-1.0, 1.0);
  double worst = 0.0;
  int used = 0;
  for (const double l_u : {1.0, 0.5, 2.0}) {
    const blocks::cobot::PrototypeGeometry g(l_u);
    for (int n = 0; n < 2000; ++n) {
      PathPoint p;
      p.R = Vector3d(U1(rng), U1(rng), kPi * U1(rng));
      p.T = Vector3d(U1(rng), U1(rng), U1(rng));  // any 3-vector, not necessarily unit
      p.kN = 2.0 * Vector3d(U1(rng), U1(rng), U1(rng));
      ResizePoint e;
      e.E = Vector2d(0.2 + 0.15 * U1(rng), kPi * U1(rng));
      e.dE = Vector2d(U1(rng), U1(rng));
      e.ddE = 2.0 * Vector2d(U1(rng), U1(rng));
      const double U = U1(rng);
      if (blocks::cobot::direct_wheel_velocity(g, p, e).norm() < 0.05) {
        continue;
      }
      ++used;
      const WheelKinematics a = blocks::cobot::chapter4_route(g, p, e, U);
      const WheelKinematics b = blocks::cobot::closed_form(p, e, U, l_u);
      CHECK_NEAR(blocks::cobot::direct_wheel_acceleration(g, p, e), a.a, kRoundoff);  // S-40
      for (const double err :
           {rel(a.r, b.r), rel(a.v, b.v), rel(a.a, b.a), rel1(a.Q, b.Q), rel1(a.sigma, b.sigma),
            rel(a.t, b.t), rel(a.M_iR, b.M_iR), rel(a.M_iE, b.M_iE), rel1(a.d2s_dsi2, b.d2s_dsi2),
            rel(a.kn, b.kn), rel1(a.kappa, b.kappa), rel1(a.u, b.u), rel1(a.phi_dot, b.phi_dot),
            std::abs(std::remainder(a.phi - b.phi, 2.0 * kPi))}) {
        worst = std::max(worst, err);
      }
    }
  }
  CHECK(used > 5000);
  CHECK(worst <= 1e-10);
}

// =============================================================================================
// Hand cases (STYLE 7): turn in place, straight translation, pure resize, reversing

namespace {

// Both routes of the prototype at one state, l_u = 1.
std::vector<WheelKinematics> both_routes(const PathPoint& p, const ResizePoint& e, double U) {
  const blocks::cobot::PrototypeGeometry g;
  return {blocks::cobot::chapter4_route(g, p, e, U), blocks::cobot::closed_form(p, e, U)};
}

PathPoint path_point(const Vector3d& R, const Vector3d& T, const Vector3d& kN) {
  PathPoint p;
  p.R = R;
  p.T = T;
  p.kN = kN;
  return p;
}

}  // namespace

TEST_CASE("Turn in place: wheel on a circle of radius l, kappa = 1/l, body-frame rate 0") {
  // Exact algebra on a few numbers: kRoundoff.
  const double l = 0.25, alpha = 0.4, U = 0.5;
  const PathPoint p = path_point(Vector3d(0.1, -0.2, 0.3), Vector3d(0, 0, 1), Vector3d::Zero());
  const double psi = 0.3 + alpha;
  for (const WheelKinematics& k : both_routes(p, blocks::cobot::constant_size(l, alpha), U)) {
    CHECK_NEAR(k.t, v2(-std::sin(psi), std::cos(psi)), kRoundoff);  // t_i = e_t
    CHECK_NEAR(k.kappa, 1.0 / l, kRoundoff);
    CHECK_NEAR(k.kn, -v2(std::cos(psi), std::sin(psi)) / l, kRoundoff);  // towards the centre
    CHECK_NEAR(k.u, U * l, kRoundoff);
    CHECK_NEAR(k.sigma, 1.0 / l, kRoundoff);
    CHECK_NEAR(k.d2s_dsi2, 0.0, kRoundoff);
    CHECK_NEAR(k.phi_dot, U, kRoundoff);                                    // = thetadot, S-66
    CHECK_NEAR(blocks::cobot::body_rate(k.phi_dot, U, p), 0.0, kRoundoff);  // S-67
  }
}

TEST_CASE("Straight translation: t_i = T_xy, u_i = U, no curvature, no steering") {
  const PathPoint p = path_point(Vector3d(0.4, 0.1, 0.0), Vector3d(0.6, 0.8, 0), Vector3d::Zero());
  for (const double alpha : kAlpha) {
    for (const WheelKinematics& k : both_routes(p, blocks::cobot::constant_size(0.2, alpha), 0.5)) {
      CHECK_NEAR(k.t, v2(0.6, 0.8), kRoundoff);
      CHECK_NEAR(k.u, 0.5, kRoundoff);
      CHECK_NEAR(k.kn, v2(0, 0), kRoundoff);
      CHECK_NEAR(k.phi_dot, 0.0, kRoundoff);
      CHECK_NEAR(k.phi, std::atan2(0.8, 0.6), kRoundoff);
    }
  }
}

TEST_CASE("Pure resize: the wheel rolls along its slide, t_i = e_r, u_i = U l_i'") {
  const PathPoint p = path_point(Vector3d(0, 0, 0.2), Vector3d::Zero(), Vector3d::Zero());
  ResizePoint e = blocks::cobot::constant_size(0.2, 1.0);
  e.dE << 2.0, 0.0;
  for (const WheelKinematics& k : both_routes(p, e, 0.5)) {
    CHECK_NEAR(k.t, v2(std::cos(1.2), std::sin(1.2)), kRoundoff);
    CHECK_NEAR(k.u, 1.0, kRoundoff);
    CHECK_NEAR(k.phi_dot, 0.0, kRoundoff);
  }
}

TEST_CASE("Reversing U flips u_i and phi_dot_i only (SPEC 3.7)") {
  const PathPoint p = blocks::cobot::helix_path(2.0, 0.464, 1.0);
  const ResizePoint e = blocks::cobot::forced_resize(2.0, {}, {}, kAlpha[2]);
  const std::vector<WheelKinematics> fwd = both_routes(p, e, 0.5);
  const std::vector<WheelKinematics> back = both_routes(p, e, -0.5);
  for (int r = 0; r < 2; ++r) {
    CHECK_NEAR(back[r].u, -fwd[r].u, kRoundoff);
    CHECK_NEAR(back[r].phi_dot, -fwd[r].phi_dot, kRoundoff);
    CHECK_NEAR(back[r].t, fwd[r].t, kRoundoff);
    CHECK_NEAR(back[r].kn, fwd[r].kn, kRoundoff);
    CHECK_NEAR(back[r].phi, fwd[r].phi, kRoundoff);
  }
}

// =============================================================================================
// SPEC 2.9 guard

TEST_CASE("Guard: a wheel at the instantaneous centre of rotation throws std::domain_error") {
  // Prototype, psi = 0, l = 0.2, T = [0, -0.2, 1]: v_i = J_R T = [0, -0.2 + 0.2] = 0 exactly.
  const PathPoint p = path_point(Vector3d::Zero(), Vector3d(0, -0.2, 1), Vector3d::Zero());
  const ResizePoint e = blocks::cobot::constant_size(0.2, 0.0);
  const blocks::cobot::PrototypeGeometry g;
  CHECK_THROWS_WITH_AS(blocks::cobot::chapter4_route(g, p, e, 0.5),
                       doctest::Contains("instantaneous centre of rotation"), std::domain_error);
  CHECK_THROWS_WITH_AS(blocks::cobot::closed_form(p, e, 0.5),
                       doctest::Contains("|v_i| = |dr_i/ds| = 0 < 1e-09"), std::domain_error);
  // Offset wheel: v_i = [T_1 - d T_3, T_2 + l T_3] = 0 for T = [d, -l, 1].
  const blocks::cobot::OffsetGeometry off(0.03);
  const PathPoint q = path_point(Vector3d::Zero(), Vector3d(0.03, -0.2, 1), Vector3d::Zero());
  CHECK_THROWS_WITH_AS(blocks::cobot::chapter4_route(off, q, e, 0.5),
                       doctest::Contains("chapter4_route(offset(d=0.03, l_u=1))"),
                       std::domain_error);
  // Just above and below the threshold kMinWheelPathSpeed = 1e-9.
  const PathPoint above = path_point(Vector3d::Zero(), Vector3d(2e-9, -0.2, 1), Vector3d::Zero());
  const PathPoint below = path_point(Vector3d::Zero(), Vector3d(5e-10, -0.2, 1), Vector3d::Zero());
  CHECK_NOTHROW(blocks::cobot::chapter4_route(g, above, e, 0.5));
  CHECK_NOTHROW(blocks::cobot::closed_form(above, e, 0.5));
  CHECK_THROWS_AS(blocks::cobot::chapter4_route(g, below, e, 0.5), std::domain_error);
  CHECK_THROWS_AS(blocks::cobot::closed_form(below, e, 0.5), std::domain_error);
}

// =============================================================================================
// Chapter-5 facts (SPEC 6), printed with 5 decimals unless noted: kPrinted5 = 5e-6

TEST_CASE("Fig 5.13/5.14: helix c = 1, l = 0.2: wheel circles, speed ratios, phi_i(0)") {
  const double U = 0.5, k = std::hypot(0.464, 1.0);
  const std::vector<double> rho = {0.64500, 0.50527, 0.30751};    // radii 1/|kappa_i| [m]
  const std::vector<double> curv = {1.55038, 1.97915, 3.25194};   // 1/rho_i [1/m]
  const std::vector<double> ratio = {0.58509, 0.45833, 0.27894};  // u_i/U
  const std::vector<double> phi0 = {1.41513, 1.97777, 1.23958};   // phi_i(0) [rad]
  const std::vector<double> s_jump = {1.9033, 1.2830, 2.0968};    // atan2 jump +pi -> -pi [m]
  for (int i = 0; i < 3; ++i) {
    INFO("wheel " << i + 1);
    const ResizePoint e = blocks::cobot::constant_size(0.2, kAlpha[i]);
    for (const WheelKinematics& w : both_routes(blocks::cobot::helix_path(0.0, 0.464, 1.0), e, U)) {
      CHECK_NEAR(1.0 / std::abs(w.kappa), rho[i], kPrinted5);
      CHECK_NEAR(w.kappa, curv[i], kPrinted5);
      CHECK_NEAR(w.u / U, ratio[i], kPrinted5);
      CHECK_NEAR(w.phi, phi0[i], kPrinted5);
      CHECK_NEAR(w.phi_dot / U, 0.90711, kPrinted5);  // slope d phi_i/ds = 1/k
    }
    for (const double s : linspace(0.0, 2.0 * kPi * k, 13)) {  // rigid rotation about the axis
      const PathPoint p = blocks::cobot::helix_path(s, 0.464, 1.0);
      for (const WheelKinematics& w : both_routes(p, e, U)) {
        CHECK_NEAR(blocks::cobot::body_rate(w.phi_dot, U, p), 0.0, kRoundoff);  // S-67
        CHECK_NEAR(std::remainder(w.phi - phi0[i] - s / k, 2.0 * kPi), 0.0, kPrinted5);
      }
    }
    // Printed jump position to 4 decimals (5e-5 m); 1e-3 m either side phi_i is within 1e-3 of pi.
    const auto phi_at = [&](double s) {
      return blocks::cobot::closed_form(blocks::cobot::helix_path(s, 0.464, 1.0), e, U).phi;
    };
    CHECK(phi_at(s_jump[i] - 1e-3) > kPi - 2e-3);
    CHECK(phi_at(s_jump[i] + 1e-3) < -kPi + 2e-3);
  }
}

TEST_CASE("Fig 5.15/5.16: helix c = 2, l = 0.2: phi_i(0), u_i/U and phi_dot_i ranges") {
  // Ranges over one turn on a 200001-point grid (spacing 6.5e-5 m; the sharpest extremum, at
  // |v_i| = 0.031, moves by < 1e-6 between grid points).
  const double U = 0.5;
  const std::vector<double> phi0 = {1.32884, 2.28226, 0.53151};
  const double turn = blocks::cobot::helix_turn_length(0.464, 2.0);
  for (int i = 0; i < 3; ++i) {
    INFO("wheel " << i + 1);
    const ResizePoint e = blocks::cobot::constant_size(0.2, kAlpha[i]);
    for (const WheelKinematics& w : both_routes(blocks::cobot::helix_path(0.0, 0.464, 2.0), e, U)) {
      CHECK_NEAR(w.phi, phi0[i], kPrinted5);
    }
    double u_min = 1e9, u_max = -1e9, pd_min = 1e9, pd_max = -1e9;
    for (const double s : linspace(0.0, turn, 200001)) {
      const WheelKinematics w =
          blocks::cobot::closed_form(blocks::cobot::helix_path(s, 0.464, 2.0), e, U);
      u_min = std::min(u_min, w.u / U);
      u_max = std::max(u_max, w.u / U);
      pd_min = std::min(pd_min, w.phi_dot);
      pd_max = std::max(pd_max, w.phi_dot);
    }
    CHECK_NEAR(u_min, 0.03117, kPrinted5);
    CHECK_NEAR(u_max, 0.42082, kPrinted5);
    CHECK_NEAR(pd_min, -1.2785, kPrinted4);
    CHECK_NEAR(pd_max, 0.3563, kPrinted4);
  }
}

TEST_CASE("Fig 7.15 / ER-18: helix c = 1, l = 0.22: constant body-frame reference angles") {
  const double U = 0.5;
  const std::vector<double> phi_c = {1.40429, 2.01354, 1.18837};
  for (int i = 0; i < 3; ++i) {
    const ResizePoint e = blocks::cobot::constant_size(0.22, kAlpha[i]);
    for (const double s : {0.0, 1.0, 3.0}) {
      const PathPoint p = blocks::cobot::helix_path(s, 0.464, 1.0);
      const WheelKinematics w = blocks::cobot::closed_form(p, e, U);
      CHECK_NEAR(std::remainder(w.phi - p.R(2), 2.0 * kPi), phi_c[i], kPrinted5);  // phi - theta
    }
  }
}

TEST_CASE("Fig 5.19: helix c = 1, forced resize: phi_i(0) and the phi_dot_i range") {
  // phi_i(0) printed with 5 decimals; the rate range [0.403, 0.520] with 3 (5e-4).
  const double U = 0.5;
  const std::vector<double> phi0 = {1.40070, 2.10889, 1.02024};
  double pd_min = 1e9, pd_max = -1e9;
  for (int i = 0; i < 3; ++i) {
    const ResizePoint e0 = blocks::cobot::forced_resize(0.0, {}, {}, kAlpha[i]);
    for (const WheelKinematics& w :
         both_routes(blocks::cobot::helix_path(0.0, 0.464, 1.0), e0, U)) {
      CHECK_NEAR(w.phi, phi0[i], kPrinted5);
    }
    for (const double s : linspace(0.0, blocks::cobot::helix_turn_length(0.464, 1.0), 20001)) {
      const WheelKinematics w =
          blocks::cobot::closed_form(blocks::cobot::helix_path(s, 0.464, 1.0),
                                     blocks::cobot::forced_resize(s, {}, {}, kAlpha[i]), U);
      pd_min = std::min(pd_min, w.phi_dot);
      pd_max = std::max(pd_max, w.phi_dot);
    }
  }
  CHECK(pd_min >= 0.403 - 5e-4);
  CHECK(pd_max <= 0.520 + 5e-4);
}

TEST_CASE("Fig 5.10: line + free resize: phi_2 = pi/2, u_2 = U, ranges of wheels 1 and 3") {
  // Ranges printed with 4 decimals (kPrinted4), rates with 2 (5e-3); 10001-point grid on [0, 1].
  const double U = 0.5;
  const blocks::cobot::FreeResizeWindow w1{0.1, 0.4, 0.05}, w3{0.3, 0.4, 0.05};  // P-2
  double phi1_min = 9, phi1_max = -9, phi3_min = 9, phi3_max = -9;
  double u_min = 9, u_max = -9, pd_min = 9, pd_max = -9;
  for (const double s : linspace(0.0, 1.0, 10001)) {
    const PathPoint p = blocks::cobot::line_path(s);
    for (const WheelKinematics& k :
         both_routes(p, blocks::cobot::free_resize(s, 0.2, std::nullopt, kAlpha[1]), U)) {
      CHECK_NEAR(k.phi, kPi / 2.0, kRoundoff);
      CHECK_NEAR(k.u, U, kRoundoff);
      CHECK_NEAR(k.phi_dot, 0.0, kRoundoff);
    }
    const ResizePoint e1 = blocks::cobot::free_resize(s, 0.2, w1, kAlpha[0]);
    const ResizePoint e3 = blocks::cobot::free_resize(s, 0.2, w3, kAlpha[2]);
    const WheelKinematics k1 = blocks::cobot::closed_form(p, e1, U);
    const WheelKinematics k3 = blocks::cobot::closed_form(p, e3, U);
    const double c30 = std::cos(kPi / 6.0);  // SPEC 6 prints 0.86603
    CHECK_NEAR(k1.phi, std::atan2(1.0 - 0.5 * e1.dE(0), c30 * e1.dE(0)), kRoundoff);
    CHECK_NEAR(k3.phi, std::atan2(1.0 - 0.5 * e3.dE(0), -c30 * e3.dE(0)), kRoundoff);
    phi1_min = std::min(phi1_min, k1.phi);
    phi1_max = std::max(phi1_max, k1.phi);
    phi3_min = std::min(phi3_min, k3.phi);
    phi3_max = std::max(phi3_max, k3.phi);
    u_min = std::min({u_min, k1.u / U, k3.u / U});
    u_max = std::max({u_max, k1.u / U, k3.u / U});
    pd_min = std::min({pd_min, k1.phi_dot, k3.phi_dot});
    pd_max = std::max({pd_max, k1.phi_dot, k3.phi_dot});
  }
  CHECK_NEAR(phi1_min, 1.1286, kPrinted4);
  CHECK_NEAR(phi1_max, 1.8678, kPrinted4);
  CHECK_NEAR(phi3_min, 1.2738, kPrinted4);
  CHECK_NEAR(phi3_max, 2.0130, kPrinted4);
  CHECK_NEAR(u_min, 0.8689, kPrinted4);
  CHECK_NEAR(u_max, 1.2703, kPrinted4);
  constexpr Tol kPrinted2{5e-3, 0.0};
  CHECK_NEAR(pd_min, -3.49, kPrinted2);
  CHECK_NEAR(pd_max, 3.49, kPrinted2);
}

// =============================================================================================
// Offset operator: closed form (resize_kinematics.h) against the chapter-4 route

namespace {

// Random workspace and resize states in the ranges of the route test above.
PathPoint path_point_random(std::mt19937& rng) {
  std::uniform_real_distribution<double> U1(-1.0, 1.0);
  return path_point(Vector3d(U1(rng), U1(rng), kPi * U1(rng)), Vector3d(U1(rng), U1(rng), U1(rng)),
                    2.0 * Vector3d(U1(rng), U1(rng), U1(rng)));
}

ResizePoint resize_point_random(std::mt19937& rng) {
  std::uniform_real_distribution<double> U1(-1.0, 1.0);
  ResizePoint e;
  e.E = Vector2d(0.2 + 0.15 * U1(rng), kPi * U1(rng));
  e.dE = Vector2d(U1(rng), U1(rng));
  e.ddE = 2.0 * Vector2d(U1(rng), U1(rng));
  return e;
}

}  // namespace

TEST_CASE("chapter4_route(OffsetGeometry) equals closed_form_offset on random states") {
  // The brief's "Jacobian/Hessian route equals direct differentiation of r_i(s)" for the second
  // geometry: same measure and tolerance as the prototype test above (SPEC A.1: relative 1e-10
  // between routes; states with |v_i| < 0.05 skipped).
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> U1(-1.0, 1.0);
  double worst = 0.0;
  int used = 0;
  for (const double d : {0.03, -0.05, 0.12}) {
    for (const double l_u : {1.0, 0.5, 2.0}) {
      const blocks::cobot::OffsetGeometry g(d, l_u);
      for (int n = 0; n < 1000; ++n) {
        PathPoint p;
        p.R = Vector3d(U1(rng), U1(rng), kPi * U1(rng));
        p.T = Vector3d(U1(rng), U1(rng), U1(rng));
        p.kN = 2.0 * Vector3d(U1(rng), U1(rng), U1(rng));
        ResizePoint e;
        e.E = Vector2d(0.2 + 0.15 * U1(rng), kPi * U1(rng));
        e.dE = Vector2d(U1(rng), U1(rng));
        e.ddE = 2.0 * Vector2d(U1(rng), U1(rng));
        const double U = U1(rng);
        if (blocks::cobot::direct_wheel_velocity(g, p, e).norm() < 0.05) {
          continue;
        }
        ++used;
        const WheelKinematics a = blocks::cobot::chapter4_route(g, p, e, U);
        const WheelKinematics b = blocks::cobot::closed_form_offset(p, e, U, d, l_u);
        for (const double err :
             {rel(a.r, b.r), rel(a.v, b.v), rel(a.a, b.a), rel1(a.Q, b.Q), rel1(a.sigma, b.sigma),
              rel(a.t, b.t), rel(a.M_iR, b.M_iR), rel(a.M_iE, b.M_iE), rel1(a.d2s_dsi2, b.d2s_dsi2),
              rel(a.kn, b.kn), rel1(a.kappa, b.kappa), rel1(a.u, b.u), rel1(a.phi_dot, b.phi_dot),
              std::abs(std::remainder(a.phi - b.phi, 2.0 * kPi))}) {
          worst = std::max(worst, err);
        }
      }
    }
  }
  MESSAGE("offset closed form vs chapter-4 route: worst relative difference " << worst);
  CHECK(used > 7000);
  CHECK(worst <= 1e-10);
}

TEST_CASE("closed_form_offset with d = 0 is closed_form - r_i is OffsetGeometry::position") {
  std::mt19937 rng(44);
  for (int n = 0; n < 200; ++n) {
    const PathPoint p = path_point_random(rng);
    const ResizePoint e = resize_point_random(rng);
    const WheelKinematics a = blocks::cobot::closed_form(p, e, 0.4, 0.7);
    const WheelKinematics b = blocks::cobot::closed_form_offset(p, e, 0.4, 0.0, 0.7);
    CHECK_NEAR(a.r, b.r, kExactTol);  // same operations: identical
    CHECK_NEAR(a.a, b.a, kExactTol);
    CHECK_NEAR(a.kn, b.kn, kExactTol);
    CHECK_NEAR(a.M_iE, b.M_iE, kExactTol);
    CHECK(a.phi_dot == b.phi_dot);
    const blocks::cobot::OffsetGeometry g(0.04, 0.7);
    CHECK_NEAR(blocks::cobot::closed_form_offset(p, e, 0.4, 0.04, 0.7).r, g.position(p.R, e.E),
               kRoundoff);
  }
}

TEST_CASE("chapter4_tangent gives chapter4_route's J, Q_i, sigma_i, t_i bit for bit") {
  std::mt19937 rng(45);
  const blocks::cobot::OffsetGeometry g(0.03, 0.9);
  for (int n = 0; n < 100; ++n) {
    const PathPoint p = path_point_random(rng);
    const ResizePoint e = resize_point_random(rng);
    const WheelKinematics k = blocks::cobot::chapter4_route(g, p, e, 0.5);
    const blocks::cobot::WheelTangentTerms t =
        blocks::cobot::chapter4_tangent(g, p.R, p.T, e.E, e.dE);
    const blocks::cobot::WheelDerivatives w = g.eval(p.R, e.E);
    CHECK_NEAR(t.J_R, w.J_R, kExactTol);
    CHECK_NEAR(t.J_E, w.J_E, kExactTol);
    CHECK_NEAR(t.v, k.v, kExactTol);
    CHECK_NEAR(t.t, k.t, kExactTol);
    CHECK(t.Q == k.Q);
    CHECK(t.sigma == k.sigma);
  }
}

TEST_CASE("Guard: closed_form_offset and chapter4_tangent at |v_i| = 0 throw std::domain_error") {
  // Offset wheel, psi = 0: v_i = [T_1 - d T_3, T_2 + l T_3] = 0 for T = [d, -l, 1].
  const PathPoint q = path_point(Vector3d::Zero(), Vector3d(0.03, -0.2, 1), Vector3d::Zero());
  const ResizePoint e = blocks::cobot::constant_size(0.2, 0.0);
  CHECK_THROWS_WITH_AS(blocks::cobot::closed_form_offset(q, e, 0.5, 0.03),
                       doctest::Contains("closed_form_offset(d=0.03): wheel is at the "
                                         "instantaneous centre of rotation"),
                       std::domain_error);
  const blocks::cobot::OffsetGeometry off(0.03);
  CHECK_THROWS_WITH_AS(blocks::cobot::chapter4_tangent(off, q.R, q.T, e.E, e.dE),
                       doctest::Contains("instantaneous centre of rotation"), std::domain_error);
}

TEST_CASE("phi_i excludes -pi: a tangent along -X gives +pi on both routes (S-75)") {
  // alpha = pi, l' = -0, T = [-1, -0, 0]: the closed form's v_i = [-1, -0] exactly, and
  // std::atan2(-0.0, -1) = -pi, which S-75 excludes.
  const PathPoint p = path_point(Vector3d::Zero(), Vector3d(-1, -0.0, 0), Vector3d::Zero());
  ResizePoint e = blocks::cobot::constant_size(0.2, kPi);
  e.dE << -0.0, 0.0;
  REQUIRE(std::atan2(blocks::cobot::closed_form(p, e, 0.5).v(1), -1.0) == -kPi);
  for (const WheelKinematics& k : both_routes(p, e, 0.5)) {
    CHECK(k.phi == kPi);
  }
}

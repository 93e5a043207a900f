#pragma once
/// Shared support of the chapter-7 closed-loop tests (tests/diagrams/chapter7_*_test.cpp):
/// each experiment (SPEC 5.3 E-7.3L, E-7.3H and the variants of diagrams/cobot/exp_7_3_*.xml)
/// is run once per test executable (function-local statics), plus closed forms typed from
/// SPEC (never values produced by the engine) and log bookkeeping.

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace tests::chapter7 {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kA = 0.464;       ///< helix radius / line abscissa [m], SPEC 5.3
inline constexpr double kPush = 0.1;      ///< push speed [m/s], SPEC P-8
inline constexpr double kPeriod = 0.001;  ///< controller sample time [s], SPEC P-6 / P-11
inline constexpr double kRowDt = 0.01;    ///< output step of the experiment files [s]
/// Closed-loop results against SPEC's printed numbers (SPEC C.3: the continuous plant with a
/// sampled controller differs from SPEC's explicit-Euler schedule by up to ~1e-5 m and
/// 1e-4 rad; compare with 1e-3).
inline constexpr double kClosedLoop = 1e-3;
/// Module angles alpha_i, SPEC 5.1.
inline constexpr double kAlpha[3] = {-kPi / 6.0, kPi / 2.0, 7.0 * kPi / 6.0};

// ---- the runs ---------------------------------------------------------------------------
const Run& line_run();         ///< exp_7_3_line.xml as it is (CVODE, 4 s, 0.4 m push)
const Run& helix_c1_run();     ///< exp_7_3_helix.xml (c = 1, +0.4 m then -0.4 m)
const Run& helix_c0464_run();  ///< exp_7_3_helix_c0464.xml
/// exp_7_3_line.xml pushed 10 s (1 m) instead of 4 s (t_end 4 -> 10; U2 = U1 = 0.1 m/s
/// already keeps pushing after t_switch), with G3 = +10 (as printed) or -10 (ER-16).
const Run& line_long_run();
const Run& line_long_g3_minus_run();
const Run& damping_run();        ///< exp_7_3_line_resize_damping.xml (2 m push)
const Run& steering_loop_run();  ///< exp_7_3_line_steering_loop.xml
/// exp_7_3_line.xml with output_step 0.5 ms: CVODE (its own settings) and RK4 at 0.1 ms.
const Run& line_fine_cvode_run();
const Run& line_fine_rk4_run();
inline constexpr double kFineRowDt = 0.0005;
inline constexpr double kRk4Step = 1e-4;

/// The text of diagrams/cobot/<file> without its <figure> elements (run_text does not accept
/// them) and with each (from, to) replacement applied; each `from` must occur exactly once
/// (throws std::runtime_error otherwise, so a changed experiment file cannot pass silently).
std::string variant_text(const std::string& file,
                         const std::vector<std::pair<std::string, std::string>>& edits);

// ---- closed forms typed from SPEC ---------------------------------------------------------
struct PathPoint {
  Eigen::Vector3d R, T, kN;
};
/// Helix S-58 (a = 0.464): R = [a cos p, a sin p, c p], T, kappaN, p = s / k, k = sqrt(a^2+c^2).
PathPoint helix(double s, double c);
/// Body-frame reference steering angle of wheel i (0-based) at arc length s on the helix with
/// constant size l (E' = E'' = 0): the wheel velocity (S-41 with l' = 0)
///   r_i' = T_xy + l theta' e_t,i,  theta = c s / k,  theta' = c / k,
///   e_t,i = [-sin(theta + alpha_i), cos(theta + alpha_i)],
/// world angle atan2(r_i'), body angle = world - theta (wrapped to (-pi, pi]). For c = 1
/// (theta' = 1/k = polar rate) it is the constant pi/2 + arg(a + l e^{j alpha_i}) (Fig. 7.15).
double helix_body_angle(int i, double s, double c, double l);
/// wrap(x) = x - 2 pi round(x / 2 pi), SPEC 0.3.
inline double wrap(double x) {
  return x - 2.0 * kPi * std::round(x / (2.0 * kPi));
}

// ---- log access -------------------------------------------------------------------------
/// REQUIREs that the run completed (printing the error if not).
void require_completed(const std::string& name, const Run& r);
/// Row whose time is t (|t_row - t| < 1e-9); REQUIREs that there is one.
int row_at(const Run& r, double t);
/// Linear interpolation of y at x0 on increasing samples x (first bracketing interval);
/// REQUIREs that x0 is inside [x_first, x_last].
double interpolate(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double x0);
/// First row after which |e| stays below `threshold` until the last row; -1 if the last row
/// is not below it.
int settles_below(const Eigen::VectorXd& e, double threshold);
/// Row-wise Euclidean norm of the difference of three column pairs (a_j - b_j).
Eigen::VectorXd distance3(const Eigen::VectorXd& a1, const Eigen::VectorXd& a2,
                          const Eigen::VectorXd& a3, const Eigen::VectorXd& b1,
                          const Eigen::VectorXd& b2, const Eigen::VectorXd& b3);

}  // namespace tests::chapter7

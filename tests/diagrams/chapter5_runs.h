#pragma once
/// Shared support of the chapter-5 figure regressions (tests/diagrams/chapter5_*_test.cpp):
/// each experiment of SPEC 5.3 is run once per test executable (function-local statics), plus
/// closed forms the tests compare against (SPEC numbers and formulas typed here, never values
/// produced by the engine) and the bookkeeping for sampled extrema.

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Core>

#include "tests/support/run_diagram.h"
#include "tests/support/tolerances.h"

namespace tests::chapter5 {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kU = 0.5;              ///< m/s, SPEC 5.1
inline constexpr double kA = 0.464;            ///< helix radius [m], SPEC 5.3
inline constexpr double kL0 = 0.2;             ///< base size [m], SPEC 5.3 (P-2, P-3, "l_f = 0.2")
inline constexpr double kRowDt = 0.01;         ///< output step [s] of every experiment
inline constexpr double kRowDs = kU * kRowDt;  ///< row spacing in s [m] (0.005)
/// Module angles alpha_i, SPEC 5.1.
inline constexpr double kAlpha[3] = {-kPi / 6.0, kPi / 2.0, 7.0 * kPi / 6.0};

/// Tolerance of the dissertation's own check (integrated = reference) for every solver:
/// 1e-6 m / 1e-6 rad (RK4 measures ~1e-11 and below, CVODE at rtol 1e-10 ~1e-8).
inline constexpr double kValidation = 1e-6;
/// SPEC A.4: engine test tolerance with RK4 at 1 ms (measured values are 1e-11 or smaller).
inline constexpr double kRk4Validation = 1e-9;
/// Simulated (integrated) signal against a closed form: A.4's RK4 tolerance, absolute.
inline constexpr tests::Tol kSimTol{kRk4Validation, 0.0};
/// Kinematics outputs (u_i, phidot_i, ...) against a closed form typed in a test: the engine
/// may use the chapter-4 route, which SPEC A.1 bounds against the closed form by 1e-10 relative.
inline constexpr tests::Tol kKinTol{1e-12, 1e-10};
/// Half a unit of the last printed digit of a SPEC number with 3..6 decimals.
inline constexpr double kHalf3 = 5e-4;
inline constexpr double kHalf4 = 5e-5;
inline constexpr double kHalf5 = 5e-6;
inline constexpr double kHalf6 = 5e-7;
inline constexpr tests::Tol kPrinted5Tol{kHalf5, 0.0};
/// Closed-form algebra on O(1) numbers (the suite's kRoundoff, absolute).
inline constexpr double kRound = 1e-12;

// ---- the experiments (SPEC 5.3), each run once per executable ---------------------------
const Run& line_run();      ///< E-5.3, exp_5_3_line_free_resize.xml (RK4, 1 ms)
const Run& helix_c1_run();  ///< E-5.4.1 c = 1
const Run& helix_c2_run();  ///< E-5.4.1 c = 2
const Run& forced_run();    ///< E-5.4.2
const Run& free_run();      ///< E-5.4.3
/// The line and the free-resize helix integrated by CVODE (cvode_settings()) instead of RK4.
/// The free-resize helix is the helix run whose body-frame angles move (in the fixed-size runs
/// phidot_i - thetadot is 0 to roundoff, so the angle integral is trivially exact).
const Run& line_cvode_run();
const Run& free_cvode_run();
/// CVODE settings of the *_cvode_run()s: BDF, rtol 1e-10, atol 1e-12, no max_step. These
/// reach 6e-9 m / 2e-8 rad (line) and 1e-8 m / 2e-8 rad (free resize); rtol 1e-8 would give
/// 8e-7 m / 2e-6 rad on the line, too close to (or above) 1e-6.
engine::SimSettings cvode_settings();

// ---- closed forms typed from SPEC ---------------------------------------------------------
/// k = sqrt(a^2 + c^2), S-58.
inline double helix_k(double c) {
  return std::sqrt(kA * kA + c * c);
}
/// Run end t_end = s_end / U (SPEC C.1): line s_end = 1 m (P-2), helix one turn 2 pi k (P-5).
inline double line_t_end() {
  return 1.0 / kU;
}
inline double helix_t_end(double c) {
  return 2.0 * kPi * helix_k(c) / kU;
}

/// P-1 bump b(x) = 64 x^3 (1-x)^3 on (0, 1) and its derivatives in x (SPEC 5.2).
double bump(double x);
double bump_d1(double x);
double bump_d2(double x);
/// max |b'''| on [0, 1] = 384, at x = 0 and x = 1 (b''' = 384 - 4608 x + 11520 x^2 - 7680 x^3,
/// whose interior extrema are -171.8 and +171.8 at x = (1 -+ sqrt(0.2))/2).
inline constexpr double kBumpD3Max = 384.0;

/// Free-resize profile l(s) = l0 + dl b((s - s0)/w) and its s-derivatives (SPEC 5.2, P-1).
struct FreeProfile {
  double s0, w, dl;
  double l(double s) const { return kL0 + dl * bump((s - s0) / w); }
  double dl_ds(double s) const { return dl / w * bump_d1((s - s0) / w); }
  double d2l_ds2(double s) const { return dl / (w * w) * bump_d2((s - s0) / w); }
  /// Strictly inside the resize window (never, for a wheel without resize).
  bool inside(double s) const { return dl != 0.0 && s > s0 && s < s0 + w; }
};

/// Slider-crank l(beta) of S-5 and its derivatives S-6, S-7 (d_r = 0.1475, d_c = 0.125 m).
struct Crank {
  double l, l_b, l_bb;
};
Crank crank(double beta);

// ---- log access -------------------------------------------------------------------------
/// Column of wheel i (1-based): wcol(r, "phi", 2, "_ref") is "phi2_ref".
inline Eigen::VectorXd wcol(const Run& r, const std::string& stem, int i,
                            const std::string& suffix = "") {
  return r.col(stem + std::to_string(i) + suffix);
}

/// The dissertation's validation (Fig 5.1 comparison, SPEC A.4): the largest wheel-position
/// error |r_i,s - r_i,r| and steering-angle error |phi_i - unwrap(atan2)| over every row and
/// wheel, and where they occur.
struct Validation {
  double max_position = 0.0;  ///< m
  double max_angle = 0.0;     ///< rad
  int position_wheel = 0, angle_wheel = 0;
  double position_t = 0.0, angle_t = 0.0;
};
Validation validate(const Run& r);
/// One line for MESSAGE: "<name>: max |r_s - r_r| = ... m (wheel i, t = ...), ...".
std::string describe(const std::string& name, const Validation& v);

/// The experiment-level checks of every chapter-5 run (SPEC 4.1 comparison, A.4, C.1):
/// the run completed; rows every 0.01 s from t = 0 with the last row t_last <= t_end <
/// t_last + 0.01 (t_end from SPEC, not from the diagram); the logged-column contract; and the
/// dissertation's validation max |r_i,s - r_i,r| < tol, max |phi_i - unwrap(atan2)| < tol,
/// whose measured maxima are reported with MESSAGE. Returns the measured maxima.
Validation check_experiment(const std::string& name, const Run& r, double t_end, double tol);

/// A sampled extremum with the bound of its sampling error: a C^2 signal sampled every h has
/// its true extremum within h/2 of a sample, so the sample misses it by at most K h^2 / 8,
/// K = max |f''| near the extremum. K h^2 is estimated by the second difference of the
/// samples (max over the 5 rows around the extremum) with a safety factor 2, so
/// `sampling_error` = 2 max|f[k+1] - 2 f[k] + f[k-1]| / 8.
struct Extremum {
  double value = 0.0;
  int row = -1;
  double sampling_error = 0.0;
};
Extremum sampled_max(const Eigen::VectorXd& f, int first = 0, int last = -1);
Extremum sampled_min(const Eigen::VectorXd& f, int first = 0, int last = -1);

/// Check a sampled maximum (minimum) against a printed SPEC number with half-unit `half`:
/// true max M in [P - half, P + half] and sample m in [M - e, M] give
/// m in [P - half - e, P + half] (for a minimum: [P - half, P + half + e]).
void check_printed_max(const std::string& what, const Extremum& m, double printed, double half);
void check_printed_min(const std::string& what, const Extremum& m, double printed, double half);

/// The value of a logged signal f at time t_target a little after the last row, from the
/// last row and its logged time derivative fdot: f(t_last) + fdot(t_last) (t_target - t_last),
/// with the bound (1/2) K dt^2 of the linear extrapolation, K = 2 |f[n-1] - 2 f[n-2] + f[n-3]|
/// / h^2 (second difference of the last rows, safety factor 2), dt = t_target - t_last.
struct Extrapolated {
  double value = 0.0;
  double error = 0.0;
};
Extrapolated extrapolate(const Eigen::VectorXd& t, const Eigen::VectorXd& f,
                         const Eigen::VectorXd& fdot, double t_target);

/// Row-wise sqrt(x^2 + y^2).
inline Eigen::VectorXd hypot(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  Eigen::VectorXd out(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) out[k] = std::hypot(x[k], y[k]);
  return out;
}

}  // namespace tests::chapter5

#pragma once
/// Reference generators of chapter 5 (Fig 5.2, 5.3, 5.17): workspace paths R(s) with their
/// analytic derivatives, the swash-plate resize mechanism, and resize references E_i(s).
/// Every derivative is analytic; primes are derivatives w.r.t. the workspace arc length s [m].

#include <optional>

#include "blocks/cobot/resize_kinematics.h"

namespace blocks::cobot {

/// Straight line through (x0, 0) along +Y with theta = 0, eqs. (5.64)-(5.66) / S-57:
/// R = [x0, s, 0], T = [0, 1, 0], kappaN = 0. s, x0 in m.
PathPoint line_path(double s, double x0 = 0.464);

/// Helix of radius a [m] and orientation pitch c [m], eqs. (5.67)-(5.69) / S-58, with
/// k = sqrt(a^2 + c^2), p = s/k: R = [a cos p, a sin p, c p], T = dR/ds (|T| = 1),
/// kappaN = [-(a/k^2) cos p, -(a/k^2) sin p, 0]. Throws std::invalid_argument if a = c = 0.
PathPoint helix_path(double s, double a, double c);

/// Arc length of one helix turn, s = 2 pi k = 2 pi sqrt(a^2 + c^2), SPEC 2.11 [m].
double helix_turn_length(double a, double c);

/// Swash-plate slider-crank (SPEC 2.2): rod length d_r, crank radius d_c [m], d_c < d_r.
struct Mechanism {
  double d_r = 0.1475;  ///< connecting-rod length [m]
  double d_c = 0.125;   ///< crank (disc) radius [m]

  /// Resize distance l(beta) = d_r sqrt(1 - d_c^2 sin^2 beta / d_r^2) + d_c cos beta,
  /// eq. (3.5) / S-5 [m]; beta = crank angle [rad].
  double l(double beta) const;
  /// dl/dbeta, S-6 [m/rad].
  double l_b(double beta) const;
  /// d2l/dbeta2, S-7 [m/rad^2].
  double l_bb(double beta) const;
  /// Connecting-rod angle gamma = asin(d_c sin beta / d_r), eq. (3.2) / S-2 [rad].
  double gamma(double beta) const;
  /// Inverse of S-5 on [0, pi] by bisection (l is decreasing there; table of SPEC 2.2) [rad].
  /// Throws std::domain_error unless l(pi) <= l <= l(0) = d_r + d_c.
  double beta_from_l(double l) const;
};

/// Disc-angle reference beta(s) = c_amp sin(c_freq s) + c_off, eq. (5.70) / S-59, with the
/// units of ER-11 reading A: c_amp, c_off in rad, c_freq in rad/m.
struct DiscAngle {
  double c_amp = 0.1;   ///< amplitude [rad]
  double c_freq = 3.0;  ///< spatial frequency [rad/m]
  double c_off = 0.2;   ///< offset [rad]

  /// beta [rad], beta' [rad/m], beta'' [rad/m^2] at arc length s [m], S-59.
  void eval(double s, double& beta, double& beta_p, double& beta_pp) const;
};

/// Resize forced by the swash plate (Fig 5.17): l_i = l(beta(s)) (S-5, S-59), l_i' and l_i''
/// by the chain rule S-8 with S-6, S-7; alpha_i constant [rad], alpha_i' = alpha_i'' = 0.
ResizePoint forced_resize(double s, const DiscAngle& disc, const Mechanism& mechanism,
                          double alpha);

/// P-1 bump b(x) = 64 x^3 (1-x)^3 for 0 < x < 1, else 0 (SPEC 5.2; b(0.5) = 1). [P]
double bump(double x);
/// db/dx = 192 x^2 (1-x)^2 (1-2x) inside (0, 1), else 0 (SPEC 5.2). [P]
double bump_d(double x);
/// d2b/dx2 = 384 x (1-x) (1 - 5x + 5x^2) inside (0, 1), else 0 (SPEC 5.2). [P]
double bump_dd(double x);

/// P-1 alternative: C^2 smoothstep S(x) = 6x^5 - 15x^4 + 10x^3 on (0, 1), 0 for x <= 0 and
/// 1 for x >= 1 (SPEC 5.2, monotone expansion). [P]
double smoothstep(double x);
/// dS/dx = 30 x^2 (1-x)^2 inside (0, 1), else 0. [P]
double smoothstep_d(double x);
/// d2S/dx2 = 60 x (1-x) (1-2x) inside (0, 1), else 0. [P]
double smoothstep_dd(double x);

/// Shape of a free-resize window (SPEC 5.2): the P-1 bump (expand and retract) or the
/// smoothstep (expand and stay). [P]
enum class ResizeProfile { kBump, kSmoothstep };

/// One free-resize window of proposal P-1 (SPEC 5.2): expansion starts at s0, lasts w, peak
/// amplitude dl. [P]
struct FreeResizeWindow {
  double s0 = 0.0;  ///< start of the window [m]
  double w = 1.0;   ///< window length in s [m], > 0
  double dl = 0.0;  ///< peak change of l_i [m]
};

/// Free resize P-1 (SPEC 5.2): x = (s - s0)/w, l_i = l0 + dl b(x), l_i' = (dl/w) b'(x),
/// l_i'' = (dl/w^2) b''(x); l_i = l0 without a window; alpha_i constant. l0 in m, alpha in rad.
/// Throws std::invalid_argument if the window has w <= 0. [P]
ResizePoint free_resize(double s, double l0, std::optional<FreeResizeWindow> window, double alpha);

/// `free_resize` with the window shape chosen: kBump as above, kSmoothstep with S(x) in place
/// of b(x) (l_i = l0 + dl S(x) stays at l0 + dl after the window). [P]
ResizePoint free_resize(double s, double l0, std::optional<FreeResizeWindow> window, double alpha,
                        ResizeProfile profile);

/// Constant size: E_i = [l, alpha], E_i' = E_i'' = 0 (E-5.4.1, chapter 7 size references).
ResizePoint constant_size(double l, double alpha);

}  // namespace blocks::cobot

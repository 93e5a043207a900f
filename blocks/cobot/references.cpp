#include "blocks/cobot/references.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace blocks::cobot {

PathPoint line_path(double s, double x0) {
  PathPoint p;
  p.R << x0, s, 0.0;      // R, eq. (5.64) / S-57
  p.T << 0.0, 1.0, 0.0;   // T, eq. (5.65) / S-57
  p.kN << 0.0, 0.0, 0.0;  // kappaN, eq. (5.66) / S-57
  return p;
}

PathPoint helix_path(double s, double a, double c) {
  const double k = std::hypot(a, c);  // k = sqrt(a^2 + c^2), S-58
  if (!(k > 0.0)) {
    throw std::invalid_argument("helix_path: a and c must not both be zero");
  }
  const double p = s / k;  // p = s/k, S-58
  const double cp = std::cos(p);
  const double sp = std::sin(p);
  PathPoint h;
  h.R << a * cp, a * sp, c * p;                           // R, eq. (5.67) / S-58
  h.T << -(a / k) * sp, (a / k) * cp, c / k;              // T, eq. (5.68) / S-58
  h.kN << -(a / (k * k)) * cp, -(a / (k * k)) * sp, 0.0;  // kappaN, eq. (5.69) / S-58
  return h;
}

double helix_turn_length(double a, double c) {
  return 2.0 * std::numbers::pi * std::hypot(a, c);  // one turn s = 2 pi k, SPEC 2.11
}

// ---------------------------------------------------------------------------------------------
// Mechanism

double Mechanism::l(double beta) const {
  const double sb = std::sin(beta);
  return d_r * std::sqrt(1.0 - d_c * d_c * sb * sb / (d_r * d_r))  // l(beta), eq. (3.5) / S-5
         + d_c * std::cos(beta);
}

double Mechanism::l_b(double beta) const {
  const double k = d_c / d_r;  // k = d_c/d_r, SPEC 2.2
  const double sb = std::sin(beta);
  const double D = std::sqrt(1.0 - k * k * sb * sb);  // D, SPEC 2.2
  return -d_c * sb * (1.0 + k * std::cos(beta) / D);  // dl/dbeta, S-6
}

double Mechanism::l_bb(double beta) const {
  const double k = d_c / d_r;  // k = d_c/d_r, SPEC 2.2
  const double sb = std::sin(beta);
  const double cb = std::cos(beta);
  const double D = std::sqrt(1.0 - k * k * sb * sb);  // D, SPEC 2.2
  return -d_c * cb                                    // d2l/dbeta2, S-7
         - d_c * k * (std::cos(2.0 * beta) / D + k * k * sb * sb * cb * cb / (D * D * D));
}

double Mechanism::gamma(double beta) const {
  return std::asin(d_c * std::sin(beta) / d_r);  // gamma, eq. (3.2) / S-2
}

double Mechanism::beta_from_l(double l_target) const {
  const double l_max = l(0.0);
  const double l_min = l(std::numbers::pi);
  if (!(l_target >= l_min && l_target <= l_max)) {
    std::ostringstream msg;
    msg << "Mechanism::beta_from_l: l = " << l_target << " m is outside the crank range [" << l_min
        << ", " << l_max << "] m (d_r = " << d_r << ", d_c = " << d_c << ")";
    throw std::domain_error(msg.str());
  }
  double lo = 0.0;               // l(lo) >= l_target
  double hi = std::numbers::pi;  // l(hi) <= l_target; l decreasing on [0, pi], SPEC 2.2
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) {
      break;  // interval at machine resolution
    }
    if (l(mid) > l_target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------------------------------------
// Resize references

void DiscAngle::eval(double s, double& beta, double& beta_p, double& beta_pp) const {
  const double arg = c_freq * s;
  beta = c_amp * std::sin(arg) + c_off;                // beta(s), eq. (5.70) / S-59
  beta_p = c_amp * c_freq * std::cos(arg);             // beta', S-59
  beta_pp = -c_amp * c_freq * c_freq * std::sin(arg);  // beta'', S-59
}

ResizePoint forced_resize(double s, const DiscAngle& disc, const Mechanism& mechanism,
                          double alpha) {
  double beta = 0.0;
  double beta_p = 0.0;
  double beta_pp = 0.0;
  disc.eval(s, beta, beta_p, beta_pp);
  const double l_b = mechanism.l_b(beta);
  ResizePoint e;
  e.E << mechanism.l(beta), alpha;                                       // l_i = l(beta), S-5
  e.dE << l_b * beta_p, 0.0;                                             // l_i', S-8
  e.ddE << mechanism.l_bb(beta) * beta_p * beta_p + l_b * beta_pp, 0.0;  // l_i'', S-8
  return e;
}

double bump(double x) {
  if (!(x > 0.0 && x < 1.0)) {
    return 0.0;
  }
  const double y = x * (1.0 - x);
  return 64.0 * y * y * y;  // b(x), P-1
}

double bump_d(double x) {
  if (!(x > 0.0 && x < 1.0)) {
    return 0.0;
  }
  const double y = x * (1.0 - x);
  return 192.0 * y * y * (1.0 - 2.0 * x);  // b'(x), P-1
}

double bump_dd(double x) {
  if (!(x > 0.0 && x < 1.0)) {
    return 0.0;
  }
  return 384.0 * x * (1.0 - x) * (1.0 - 5.0 * x + 5.0 * x * x);  // b''(x), P-1
}

double smoothstep(double x) {
  if (!(x > 0.0)) {
    return 0.0;
  }
  if (!(x < 1.0)) {
    return 1.0;
  }
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));  // S(x) = 6x^5 - 15x^4 + 10x^3, SPEC 5.2
}

double smoothstep_d(double x) {
  if (!(x > 0.0 && x < 1.0)) {
    return 0.0;
  }
  const double y = x * (1.0 - x);
  return 30.0 * y * y;  // S'(x), SPEC 5.2
}

double smoothstep_dd(double x) {
  if (!(x > 0.0 && x < 1.0)) {
    return 0.0;
  }
  return 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x);  // S''(x), SPEC 5.2
}

ResizePoint free_resize(double s, double l0, std::optional<FreeResizeWindow> window, double alpha) {
  return free_resize(s, l0, window, alpha, ResizeProfile::kBump);
}

ResizePoint free_resize(double s, double l0, std::optional<FreeResizeWindow> window, double alpha,
                        ResizeProfile profile) {
  ResizePoint e;
  e.E << l0, alpha;
  e.dE.setZero();
  e.ddE.setZero();
  if (!window) {
    return e;  // wheels without a window keep l_i = l0, P-1
  }
  const FreeResizeWindow& win = *window;
  if (!(win.w > 0.0)) {
    std::ostringstream msg;
    msg << "free_resize: window length w must be > 0 m, got " << win.w;
    throw std::invalid_argument(msg.str());
  }
  const double x = (s - win.s0) / win.w;  // x, P-1
  const bool bump_shape = profile == ResizeProfile::kBump;
  const double b = bump_shape ? bump(x) : smoothstep(x);
  const double b_d = bump_shape ? bump_d(x) : smoothstep_d(x);
  const double b_dd = bump_shape ? bump_dd(x) : smoothstep_dd(x);
  e.E(0) = l0 + win.dl * b;                    // l_i, P-1
  e.dE(0) = win.dl / win.w * b_d;              // l_i', P-1
  e.ddE(0) = win.dl / (win.w * win.w) * b_dd;  // l_i'', P-1
  return e;
}

ResizePoint constant_size(double l, double alpha) {
  ResizePoint e;
  e.E << l, alpha;
  e.dE.setZero();
  e.ddE.setZero();
  return e;
}

}  // namespace blocks::cobot

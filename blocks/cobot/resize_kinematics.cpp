#include "blocks/cobot/resize_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace blocks::cobot {
namespace {

// SPEC 2.9 guard: sigma_i, t_i and phi_i are undefined and phi_dot_i unbounded at |v_i| = 0.
// Reports the failure; `who` is built only here, so the passing path does not allocate.
[[noreturn]] void wheel_does_not_move(double speed, const std::string& who) {
  std::ostringstream msg;
  msg.precision(6);
  if (!std::isfinite(speed)) {
    msg << who << ": |v_i| = |dr_i/ds| is not finite (" << speed
        << "); check R, T, kappaN, E_i, E_i', E_i''";
  } else {
    msg << who
        << ": wheel is at the instantaneous centre of rotation: |v_i| = |dr_i/ds| = " << speed
        << " < " << kMinWheelPathSpeed
        << " (sigma_i, t_i, phi_i undefined, phi_dot_i unbounded; SPEC 2.9 guard)";
  }
  throw std::domain_error(msg.str());
}

bool wheel_moves(double speed) {
  return std::isfinite(speed) && speed >= kMinWheelPathSpeed;
}

// S-75: atan2 in (-pi, pi]; std::atan2 returns -pi for y = -0, x < 0.
double angle_of(const Eigen::Vector2d& v) {
  const double phi = std::atan2(v(1), v(0));
  return phi <= -std::numbers::pi ? std::numbers::pi : phi;
}

// Q_i, sigma_i, t_i from J_i(R) T and J_i(E) E_i' (shared by chapter4_route and
// chapter4_tangent so both give the same bits).
void tangent_terms(const Eigen::Vector2d& JRT, const Eigen::Vector2d& JEE,
                   const WheelGeometry& geometry, const char* who, double& Q, double& sigma,
                   Eigen::Vector2d& v, Eigen::Vector2d& t) {
  Q = JRT.dot(JRT) + 2.0 * JEE.dot(JRT) + JEE.dot(JEE);  // Q_i, eq. (4.13) corrected / S-23
  v = JRT + JEE;                                         // v_i, S-39
  const double speed = std::sqrt(std::max(Q, 0.0));
  if (!wheel_moves(speed)) {
    wheel_does_not_move(speed, std::string(who) + "(" + geometry.name() + ")");
  }
  sigma = 1.0 / std::sqrt(Q);     // sigma_i = Q_i^(-1/2), S-23 (ER-1)
  t = JRT * sigma + JEE * sigma;  // t_i, eq. (4.6) / S-17
}

// Rows T^T H_(R) + E'^T H_(R,E) of M_R,i, eq. (4.22) corrected / S-28.
Eigen::Matrix<double, 2, 3> m_r(const WheelDerivatives& w, const PathPoint& p,
                                const ResizePoint& e) {
  Eigen::Matrix<double, 2, 3> M;
  M.row(0) = p.T.transpose() * w.H_xR + e.dE.transpose() * w.H_xRE;
  M.row(1) = p.T.transpose() * w.H_yR + e.dE.transpose() * w.H_yRE;
  return M;
}

// Rows T^T H_(E,R) + E'^T H_(E) of M_E,i, eq. (4.24) / S-29, with H_(E,R) = H_(R,E)^T.
Eigen::Matrix2d m_e(const WheelDerivatives& w, const PathPoint& p, const ResizePoint& e) {
  Eigen::Matrix2d M;
  M.row(0) = p.T.transpose() * w.H_xRE.transpose() + e.dE.transpose() * w.H_xE;
  M.row(1) = p.T.transpose() * w.H_yRE.transpose() + e.dE.transpose() * w.H_yE;
  return M;
}

}  // namespace

WheelKinematics chapter4_route(const WheelGeometry& geometry, const PathPoint& path,
                               const ResizePoint& resize, double U) {
  const Eigen::Vector3d& T = path.T;
  const Eigen::Vector3d& kN = path.kN;
  const Eigen::Vector2d& dE = resize.dE;
  const Eigen::Vector2d& ddE = resize.ddE;
  const WheelDerivatives w = geometry.eval(path.R, resize.E);  // J_i(R), J_i(E), H, (4.4)-(4.5)

  WheelKinematics k;
  k.r = w.r;                               // r_i, eq. (4.2) / S-14
  const Eigen::Vector2d JRT = w.J_R * T;   // J_i(R) T
  const Eigen::Vector2d JEE = w.J_E * dE;  // J_i(E) E_i'
  // Q_i, sigma_i, v_i, t_i: (4.13) corrected / S-23, S-39, (4.6) / S-17
  tangent_terms(JRT, JEE, geometry, "chapter4_route", k.Q, k.sigma, k.v, k.t);

  k.M_iR = m_r(w, path, resize);                        // M_R,i, eq. (4.22) corrected / S-28 (ER-3)
  k.M_iE = m_e(w, path, resize);                        // M_E,i, eq. (4.24) / S-29
  const Eigen::Vector2d B_R = k.M_iR * T + w.J_R * kN;  // M_R T + J_R kappaN, S-33
  const Eigen::Vector2d B_E = k.M_iE * dE + w.J_E * ddE;  // M_E E' + J_E E'', S-35
  const double dQ1 = 2.0 * JRT.dot(B_R) * k.sigma;        // dQ_1/ds_i, eq. (4.29) corrected / S-33
  const double dQ2 = 2.0 * (JEE.dot(B_R) + JRT.dot(B_E)) * k.sigma;  // dQ_2/ds_i, (4.30) / S-34
  const double dQ3 = 2.0 * JEE.dot(B_E) * k.sigma;                   // dQ_3/ds_i, eq. (4.31) / S-35
  const double dQ = dQ1 + dQ2 + dQ3;                                 // dQ_i/ds_i, eq. (4.27) / S-32
  k.d2s_dsi2 = -dQ / (2.0 * std::pow(k.Q, 1.5));  // d2s/ds_i^2, eq. (4.26) / S-31

  const double s2 = k.sigma * k.sigma;
  k.kn = k.M_iR * T * s2 + w.J_R * kN * s2 + JRT * k.d2s_dsi2  // kappa_i n_i, (4.25) / S-30
         + k.M_iE * dE * s2 + w.J_E * ddE * s2 + JEE * k.d2s_dsi2;
  k.a = B_R + B_E;                      // a_i, S-40
  k.kappa = cross2(k.t, k.kn);          // signed curvature t_i x kappa_i n_i, S-45
  k.u = U / k.sigma;                    // u_i = U / sigma_i, eq. (4.14) corrected / S-24 (ER-2)
  k.phi_dot = k.u * cross2(k.t, k.kn);  // phi_dot_i = u_i t_i x kappa_i n_i, eq. (4.1) / S-13
  k.phi = angle_of(k.t);                // phi_i, S-75
  return k;
}

WheelTangentTerms chapter4_tangent(const WheelGeometry& geometry, const Eigen::Vector3d& R,
                                   const Eigen::Vector3d& T, const Eigen::Vector2d& E,
                                   const Eigen::Vector2d& dE) {
  const WheelDerivatives w = geometry.eval(R, E);  // J_i(R), J_i(E), (4.4)-(4.5) / S-16
  WheelTangentTerms k;
  k.J_R = w.J_R;
  k.J_E = w.J_E;
  const Eigen::Vector2d JRT = w.J_R * T;   // J_i(R) T
  const Eigen::Vector2d JEE = w.J_E * dE;  // J_i(E) E_i'
  // Q_i, sigma_i, v_i, t_i: (4.13) corrected / S-23, S-39, (4.6) / S-17
  tangent_terms(JRT, JEE, geometry, "chapter4_tangent", k.Q, k.sigma, k.v, k.t);
  return k;
}

WheelKinematics closed_form(const PathPoint& path, const ResizePoint& resize, double U,
                            double l_u) {
  return closed_form_offset(path, resize, U, 0.0, l_u);
}

WheelKinematics closed_form_offset(const PathPoint& path, const ResizePoint& resize, double U,
                                   double d, double l_u) {
  return closed_form_second(closed_form_first(path, resize, d, l_u), path.kN, resize.ddE, U);
}

ClosedFormFirst closed_form_first(const PathPoint& path, const ResizePoint& resize, double d,
                                  double l_u) {
  if (!(l_u > 0.0) || !std::isfinite(l_u)) {
    std::ostringstream msg;
    msg << (d == 0.0 ? "closed_form" : "closed_form_offset")
        << ": unit constant l_u must be finite and > 0 [m/rad], got " << l_u;
    throw std::invalid_argument(msg.str());
  }
  ClosedFormFirst f;
  f.d = d;
  f.l_u = l_u;
  const Eigen::Vector3d& T = path.T;
  const double l = f.l = resize.E(0);
  const double l_p = f.l_p = resize.dE(0);
  const double psi = path.R(2) / l_u + resize.E(1);  // psi_i = theta + alpha_i, SPEC 2.1
  const double c = f.c = std::cos(psi);
  const double s_ = f.s_ = std::sin(psi);
  const Eigen::Vector2d e_r(c, s_);                    // radial unit vector e_r,i, SPEC 2.1
  const Eigen::Vector2d e_t(-s_, c);                   // tangential unit vector e_t,i, SPEC 2.1
  const double omega = f.omega = T(2) / l_u + resize.dE(1);  // omega_i, SPEC 2.9

  WheelKinematics& k = f.k;
  k.r = path.R.head<2>() + l * e_r;  // r_i, S-73 / eqs. (5.1), (5.2)
  if (d != 0.0) {
    k.r += d * e_t;  // + d e_t (offset operator, header)
  }
  k.v = T.head<2>() + (l_p - d * omega) * e_r + l * omega * e_t;  // v_i, S-48 (+ offset terms)
  k.Q = k.v.squaredNorm();  // Q_i = |v_i|^2, S-23
  const double speed = f.speed = std::sqrt(k.Q);
  if (!wheel_moves(speed)) {
    std::ostringstream who;
    who << "closed_form";
    if (d != 0.0) {
      who << "_offset(d=" << d << ")";
    }
    wheel_does_not_move(speed, who.str());
  }
  k.sigma = 1.0 / speed;  // sigma_i = 1/|v_i|, S-41
  k.t = k.v / speed;      // t_i, S-42

  const double q_x = -l * c + d * s_;         // d2x/dpsi2, wheel_geometry.h
  const double q_y = -l * s_ - d * c;         // d2y/dpsi2
  const double A_x = q_x * omega - s_ * l_p;  // SPEC 2.8 (d = 0: -(l c omega + s_ l'))
  const double A_y = q_y * omega + c * l_p;   // SPEC 2.8 (d = 0: -(l s_ omega - c l'))

  k.M_iR << 0.0, 0.0, A_x / l_u,  // M_R,i, SPEC 2.8 / header
      0.0, 0.0, A_y / l_u;
  k.M_iE << -s_ * omega, A_x,  // M_E,i, SPEC 2.8 / header
      c * omega, A_y;
  k.phi = angle_of(k.v);  // phi_i, S-47 / S-75
  return f;
}

WheelKinematics closed_form_second(const ClosedFormFirst& f, const Eigen::Vector3d& kN,
                                   const Eigen::Vector2d& ddE, double U) {
  const double l = f.l, l_p = f.l_p, d = f.d, omega = f.omega;
  const double l_pp = ddE(0);
  const Eigen::Vector2d e_r(f.c, f.s_);
  const Eigen::Vector2d e_t(-f.s_, f.c);
  const double omega_p = kN(2) / f.l_u + ddE(1);  // omega_i', SPEC 2.9

  WheelKinematics k = f.k;
  k.a = kN.head<2>() + (l_pp - d * omega_p - l * omega * omega) * e_r  // a_i, S-49 (+ offset)
        + (2.0 * l_p * omega + l * omega_p - d * omega * omega) * e_t;
  const double va = k.v.dot(k.a);
  const double vxa = cross2(k.v, k.a);
  k.d2s_dsi2 = -va / (k.Q * k.Q);             // d2s/ds_i^2, S-43
  k.kn = k.a / k.Q - va * k.v / (k.Q * k.Q);  // kappa_i n_i, S-44
  k.kappa = vxa / (k.Q * f.speed);            // kappa_i, S-45
  k.u = U * f.speed;                          // u_i = U |v_i|, S-41
  k.phi_dot = U * vxa / k.Q;                  // phi_dot_i, S-46
  return k;
}

Eigen::Vector2d direct_wheel_velocity(const WheelGeometry& geometry, const PathPoint& path,
                                      const ResizePoint& resize) {
  const WheelDerivatives w = geometry.eval(path.R, resize.E);
  return w.J_R * path.T + w.J_E * resize.dE;  // v_i, S-39
}

Eigen::Vector2d direct_wheel_acceleration(const WheelGeometry& geometry, const PathPoint& path,
                                          const ResizePoint& resize) {
  const WheelDerivatives w = geometry.eval(path.R, resize.E);
  return m_r(w, path, resize) * path.T + w.J_R * path.kN  // a_i, S-40
         + m_e(w, path, resize) * resize.dE + w.J_E * resize.ddE;
}

double theta_dot(double U, const PathPoint& path, double l_u) {
  return U * path.T(2) / l_u;  // thetadot, S-66
}

double body_rate(double phi_dot, double U, const PathPoint& path, double l_u) {
  return phi_dot - theta_dot(U, path, l_u);  // phi_dot_i^C, S-67
}

}  // namespace blocks::cobot

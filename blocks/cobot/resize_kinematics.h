#pragma once
/// Resize kinematics of one wheel: from the workspace reference (R, T, kappaN) at arc length s
/// and the resize reference (E_i, E_i', E_i'') to the wheel tangent, speed ratio, curvature,
/// wheel speed and steering rate (dissertation chapter 4; SPEC sections 2.5-2.9, 3).
///
/// Two routes compute the same `WheelKinematics`:
///   * `chapter4_route`: the dissertation's route through the Jacobians and Hessians of any
///     wheel operator L_i (S-17, S-23..S-35, S-30, S-24, S-13), corrected forms ER-1..ER-6;
///   * `closed_form`: the prototype operator only, through v_i = dr_i/ds and a_i = d2r_i/ds2
///     (S-41..S-49); `closed_form_offset` the same for the offset operator of OffsetGeometry.
/// They agree to rounding (SPEC A.1); the tests hold them to each other and to finite
/// differences of r_i(s).
///
/// Units: s, R, r_i in m (R_3 = l_u theta); T, t_i dimensionless; kappaN, kappa_i n_i in 1/m;
/// U, u_i in m/s; phi_i in rad; phi_dot_i in rad/s.

#include <Eigen/Core>

#include "blocks/cobot/wheel_geometry.h"

namespace blocks::cobot {

/// Workspace reference at arc length s: R(s), T = dR/ds, kappaN = d2R/ds2 (SPEC 2.1).
struct PathPoint {
  Eigen::Vector3d R;   ///< [X, Y, l_u theta] [m]
  Eigen::Vector3d T;   ///< dR/ds [-]; unit length for the references of SPEC 2.11
  Eigen::Vector3d kN;  ///< kappaN = d2R/ds2 [1/m]
};

/// Resize reference of wheel i at arc length s.
struct ResizePoint {
  Eigen::Vector2d E;    ///< E_i = [l_i, alpha_i] [m, rad]
  Eigen::Vector2d dE;   ///< E_i' = dE_i/ds [-, rad/m]
  Eigen::Vector2d ddE;  ///< E_i'' = d2E_i/ds2 [1/m, rad/m^2]
};

/// Chapter-4 quantities of wheel i at one point of the reference.
struct WheelKinematics {
  Eigen::Vector2d r;   ///< r_i = L_i(R, E_i), eq. (4.2) / S-14 [m]
  Eigen::Vector2d v;   ///< v_i = dr_i/ds, S-39 [-]
  Eigen::Vector2d a;   ///< a_i = d2r_i/ds2, S-40 [1/m]
  double Q = 0.0;      ///< Q_i = |v_i|^2, eq. (4.13) corrected / S-23 [-]
  double sigma = 0.0;  ///< sigma_i = ds/ds_i = Q_i^(-1/2), S-23 (ER-1) [-]
  Eigen::Vector2d t;   ///< wheel unit tangent t_i, eq. (4.6) / S-17 [-]
  /// M_R,i with dJ_i(R)/ds_i = M_R,i sigma_i, eq. (4.22) corrected / S-28 [1/m]. Named M_iR
  /// (like J_iR) because <cmath> defines the macro M_E.
  Eigen::Matrix<double, 2, 3> M_iR;
  Eigen::Matrix2d M_iE;   ///< M_E,i with dJ_i(E)/ds_i = M_E,i sigma_i, (4.24) / S-29
  double d2s_dsi2 = 0.0;  ///< acceleration ratio d2s/ds_i^2, eq. (4.26) / S-31 [1/m]
  Eigen::Vector2d kn;     ///< wheel curvature vector kappa_i n_i, eq. (4.25) / S-30 [1/m]
  double kappa = 0.0;     ///< signed wheel curvature, S-45 [1/m]
  double u = 0.0;         ///< wheel speed u_i = U/sigma_i, eq. (4.14) corrected / S-24 [m/s]
  double phi_dot = 0.0;   ///< world steering rate, eq. (4.1) / S-13 [rad/s]
  double phi = 0.0;       ///< world steering angle atan2(t_y, t_x) in (-pi, pi], S-75 [rad]
};

/// Smallest wheel-path speed |v_i| = |dr_i/ds| accepted (SPEC 2.9 guard).
constexpr double kMinWheelPathSpeed = 1e-9;

/// Planar cross product a x b = a_x b_y - a_y b_x (SPEC 0.3).
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a(0) * b(1) - a(1) * b(0);
}

/// The dissertation's chapter-4 route for any wheel operator, in the evaluation order of
/// SPEC 2.7: J_R, J_E, H -> Q_i (4.13)/S-23, sigma_i = Q_i^(-1/2) -> t_i (4.6)/S-17 ->
/// M_R,i, M_E,i (4.21)-(4.24)/S-28, S-29 -> dQ_i/ds_i (4.27)-(4.31)/S-32..S-35 ->
/// d2s/ds_i^2 (4.26)/S-31 -> kappa_i n_i (4.25)/S-30 -> u_i (4.14)/S-24 -> phi_dot_i (4.1)/S-13.
/// v_i (S-39) and a_i (S-40) are filled from the same Jacobians and M matrices; kappa_i =
/// t_i x kappa_i n_i (S-45); phi_i by S-75. U is the signed workspace speed [m/s].
/// Throws std::domain_error if |v_i| < kMinWheelPathSpeed (wheel at the instantaneous centre
/// of rotation, SPEC 2.9).
WheelKinematics chapter4_route(const WheelGeometry& geometry, const PathPoint& path,
                               const ResizePoint& resize, double U);

/// The first-order part of the chapter-4 route (what Fig 5.4's WheelTangent computes).
struct WheelTangentTerms {
  Eigen::Matrix<double, 2, 3> J_R;  ///< J_i(R), eq. (4.4) / S-16 [-]
  Eigen::Matrix2d J_E;              ///< J_i(E), eq. (4.5) / S-16 [-, m/rad]
  Eigen::Vector2d v;                ///< v_i = J_i(R) T + J_i(E) E_i', S-39 [-]
  double Q = 0.0;                   ///< Q_i = |v_i|^2, eq. (4.13) corrected / S-23 [-]
  double sigma = 0.0;               ///< sigma_i = ds/ds_i = Q_i^(-1/2), S-23 (ER-1) [-]
  Eigen::Vector2d t;                ///< t_i, eq. (4.6) / S-17 [-]
};

/// J_i(R), J_i(E) of `geometry` at (R, E_i), then Q_i (4.13)/S-23, sigma_i = Q_i^(-1/2) and
/// t_i (4.6)/S-17 exactly as `chapter4_route` computes them (same operations, same bits).
/// Throws std::domain_error like `chapter4_route`.
WheelTangentTerms chapter4_tangent(const WheelGeometry& geometry, const Eigen::Vector3d& R,
                                   const Eigen::Vector3d& T, const Eigen::Vector2d& E,
                                   const Eigen::Vector2d& dE);

/// Closed form for the prototype operator (5.1), (5.2): v_i (S-48), a_i (S-49), then
/// sigma_i, u_i (S-41), t_i (S-42), d2s/ds_i^2 (S-43), kappa_i n_i (S-44), kappa_i (S-45),
/// phi_dot_i (S-46), phi_i (S-47, S-75); M_R,i, M_E,i from the products of SPEC 2.8.
/// l_u: unit constant [m/rad]. Throws std::domain_error like `chapter4_route`.
/// Same as `closed_form_offset(path, resize, U, 0.0, l_u)`.
WheelKinematics closed_form(const PathPoint& path, const ResizePoint& resize, double U,
                            double l_u = 1.0);

/// Closed form for the offset operator of `OffsetGeometry` (wheel at perpendicular offset d
/// from its slide; d = 0 is the prototype). Not in the dissertation; derived like S-48/S-49.
/// With psi_i = R_3/l_u + alpha_i, e_r = [cos psi_i, sin psi_i], e_t = [-sin psi_i, cos psi_i],
/// de_r/ds = omega_i e_t, de_t/ds = -omega_i e_r, omega_i = T_3/l_u + alpha_i',
/// omega_i' = kappaN_3/l_u + alpha_i'':
///
///   r_i = [X, Y] + l_i e_r + d e_t
///   v_i = [T_1, T_2] + (l_i' - d omega_i) e_r + l_i omega_i e_t
///   a_i = [kN_1, kN_2] + (l_i'' - d omega_i' - l_i omega_i^2) e_r
///                      + (2 l_i' omega_i + l_i omega_i' - d omega_i^2) e_t
///
/// (differentiate v_i once more: d/ds[(l' - d omega) e_r] = (l'' - d omega') e_r +
/// (l' - d omega) omega e_t, d/ds[l omega e_t] = (l' omega + l omega') e_t - l omega^2 e_r).
/// Then S-41..S-47 as for the prototype. The M matrices follow from the Hessians in
/// wheel_geometry.h, with q_x = -l c + d s_, q_y = -l s_ - d c (c = cos psi_i, s_ = sin psi_i),
/// A_x = q_x omega_i - s_ l_i', A_y = q_y omega_i + c l_i':
///
///   M_R,i = [[0, 0, A_x/l_u], [0, 0, A_y/l_u]]      M_E,i = [[-s_ omega_i, A_x], [c omega_i, A_y]]
///
/// (with d = 0 these are the SPEC 2.8 products). d [m], l_u [m/rad] > 0. Throws
/// std::domain_error like `chapter4_route`, std::invalid_argument for l_u <= 0.
WheelKinematics closed_form_offset(const PathPoint& path, const ResizePoint& resize, double U,
                                   double d, double l_u = 1.0);

/// closed_form_offset in two stages, for a block whose outputs depend on fewer inputs than
/// the whole (WheelKinematics): the first reads R, T, E, E' only (r, v, Q, sigma, t, M_R,i,
/// M_E,i, phi; throws like closed_form_offset), the second adds kappaN and E'' and the speed U
/// (a, d2s/ds_i^2, kn, kappa, u, phi_dot). closed_form_offset is exactly first then second.
struct ClosedFormFirst {
  WheelKinematics k;  ///< the first-stage fields
  double c = 1.0, s_ = 0.0, l = 0.0, l_p = 0.0, omega = 0.0, speed = 0.0, d = 0.0, l_u = 1.0;
};
ClosedFormFirst closed_form_first(const PathPoint& path, const ResizePoint& resize, double d,
                                  double l_u);
WheelKinematics closed_form_second(const ClosedFormFirst& first, const Eigen::Vector3d& kN,
                                   const Eigen::Vector2d& ddE, double U);

/// v_i = dr_i/ds = J_i(R) T + J_i(E) E_i', S-39 (no guard).
Eigen::Vector2d direct_wheel_velocity(const WheelGeometry& geometry, const PathPoint& path,
                                      const ResizePoint& resize);

/// a_i = d2r_i/ds2 = M_R,i T + J_i(R) kappaN + M_E,i E_i' + J_i(E) E_i'', S-40 (no guard).
Eigen::Vector2d direct_wheel_acceleration(const WheelGeometry& geometry, const PathPoint& path,
                                          const ResizePoint& resize);

/// Robot angular rate thetadot = U T_3 / l_u, S-66 [rad/s].
double theta_dot(double U, const PathPoint& path, double l_u = 1.0);

/// Body-frame (C-frame) steering rate phi_dot_i^C = phi_dot_i - U T_3 / l_u, S-66, S-67
/// [rad/s]; phi_dot is the world steering rate of eq. (4.1) / S-13.
double body_rate(double phi_dot, double U, const PathPoint& path, double l_u = 1.0);

}  // namespace blocks::cobot

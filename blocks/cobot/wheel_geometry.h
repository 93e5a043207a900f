#pragma once
/// Wheel operators r_i = L_i(R, E_i) of the resize kinematics, eq. (4.2) / S-14.
///
/// Chapter 4 of the dissertation is written for any wheel operator: it needs only the
/// position r_i, the Jacobians J_i(R), J_i(E) and the Hessians of x_i and y_i at one
/// configuration (R, E_i). `WheelGeometry` is that interface; `PrototypeGeometry` is the
/// prototype's operator (5.1)-(5.62), `OffsetGeometry` a second operator that exists to show the
/// chapter-4 route does not depend on the prototype's form.
///
/// Coordinates (SPEC 2.1): R = [X, Y, R_3] with R_3 = l_u theta (m), E_i = [l_i, alpha_i]
/// (m, rad). "Derivative w.r.t. theta" means w.r.t. R_3, i.e. each differentiation by R_3
/// divides the rad-derivative by l_u (S-16, SPEC 2.8).

#include <string>

#include <Eigen/Core>

namespace blocks::cobot {

/// Everything chapter 4 needs of L_i at one configuration (R, E_i). Hessian layout SPEC 2.7:
/// row index first; the mixed blocks have rows E (l, alpha) and columns R (X, Y, R_3).
/// H_ix(E,R) = H_ix(R,E)^T is not stored separately.
struct WheelDerivatives {
  Eigen::Vector2d r;                         ///< r_i = L_i(R, E_i), eq. (4.2) / S-14 [m]
  Eigen::Matrix<double, 2, 3> J_R;           ///< J_i(R) = dr_i/dR, eq. (4.4) / S-16 [-]
  Eigen::Matrix2d J_E;                       ///< J_i(E) = dr_i/dE_i, eq. (4.5) / S-16 [-, m/rad]
  Eigen::Matrix3d H_xR, H_yR;                ///< H_ix(R), H_iy(R) [1/m]
  Eigen::Matrix<double, 2, 3> H_xRE, H_yRE;  ///< H_ix(R,E), H_iy(R,E): rows E, cols R
  Eigen::Matrix2d H_xE, H_yE;                ///< H_ix(E), H_iy(E)
};

/// A wheel operator L_i: position of wheel i and its first and second partial derivatives.
class WheelGeometry {
 public:
  virtual ~WheelGeometry();

  /// Position, Jacobians and Hessians at (R, E_i) = ([X, Y, R_3], [l_i, alpha_i]).
  virtual WheelDerivatives eval(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const = 0;

  /// Position only, r_i = L_i(R, E_i), eq. (4.2) / S-14 [m].
  virtual Eigen::Vector2d position(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const = 0;

  /// Short human-readable name, e.g. "prototype(l_u=1)".
  virtual std::string name() const = 0;
};

/// Prototype wheel operator, eqs. (5.1), (5.2) / S-37, S-38, psi_i = R_3/l_u + alpha_i:
///
///   x_i = X + l_i cos(psi_i),   y_i = Y + l_i sin(psi_i)
///
/// Derivatives (5.3)-(5.62) as tabulated in SPEC 2.8 (c = cos psi_i, s_ = sin psi_i), with one
/// factor 1/l_u per differentiation by R_3.
class PrototypeGeometry final : public WheelGeometry {
 public:
  /// l_u: unit constant converting theta to a length [m/rad]; must be > 0.
  explicit PrototypeGeometry(double l_u = 1.0);

  WheelDerivatives eval(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const override;
  Eigen::Vector2d position(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const override;
  std::string name() const override;

  /// Unit constant l_u [m/rad].
  double l_u() const { return l_u_; }

 private:
  double l_u_;
};

/// Wheel at perpendicular offset d from its radial slide (not in the dissertation; a test
/// operator proving that chapter 4 is general in L_i). With psi = R_3/l_u + alpha,
/// e_r = [cos psi, sin psi], e_t = [-sin psi, cos psi], c = cos psi, s_ = sin psi:
///
///   r = [X, Y] + l e_r + d e_t:   x = X + l c - d s_,   y = Y + l s_ + d c
///
/// Derived by hand with de_r/dpsi = e_t, de_t/dpsi = -e_r, so dr/dpsi = l e_t - d e_r =
/// [-l s_ - d c, l c - d s_] =: [p_x, p_y] and d2r/dpsi2 = -l e_r - d e_t = [-l c + d s_,
/// -l s_ - d c] =: [q_x, q_y]; dr/dl = e_r, d2r/(dl dpsi) = e_t, d2r/dl2 = 0:
///
///   J_R   = [[1, 0, p_x/l_u], [0, 1, p_y/l_u]]          J_E = [[c, p_x], [s_, p_y]]
///   H_xR  = q_x/l_u^2 at (R_3, R_3), else 0             H_yR = q_y/l_u^2 at (R_3, R_3), else 0
///   H_xRE = [[0, 0, -s_/l_u], [0, 0, q_x/l_u]]          H_yRE = [[0, 0, c/l_u], [0, 0, q_y/l_u]]
///   H_xE  = [[0, -s_], [-s_, q_x]]                      H_yE  = [[0, c], [c, q_y]]
///
/// With d = 0 every entry reduces to the prototype's (5.3)-(5.62).
class OffsetGeometry final : public WheelGeometry {
 public:
  /// d: perpendicular offset of the wheel from the slide axis [m], positive towards e_t;
  /// l_u: unit constant [m/rad], must be > 0.
  explicit OffsetGeometry(double d, double l_u = 1.0);

  WheelDerivatives eval(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const override;
  Eigen::Vector2d position(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const override;
  std::string name() const override;

  /// Offset d [m].
  double d() const { return d_; }
  /// Unit constant l_u [m/rad].
  double l_u() const { return l_u_; }

 private:
  double d_;
  double l_u_;
};

}  // namespace blocks::cobot

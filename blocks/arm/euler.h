#pragma once
/// Math core: the three Euler-angle conventions of Doc B (SPEC 8.3), intrinsic rotations
/// post-multiplied, both ways, with their ranges, alternative triples and singular cases.
///
///   K-10 roll-yaw-roll  (RYR, z-x'-z''): R_z(alpha) R_x(beta) R_z(gamma),   beta in [0, pi]
///   K-11 roll-pitch-yaw (RPY, z-y'-x''): R_z(phi) R_y(theta) R_x(phit),     theta in [-pi/2, pi/2]
///   K-12 roll-pitch-roll(RPR, z-y'-z''): R_z(vt) R_y(lam) R_z(sig),         lam in [0, pi]
///        (labels corrected, EK-10; lam = pi: (3,3) = -1, EK-11)
///
/// Alternative triples giving the same matrix: RYR (alpha+pi, -beta, gamma+pi) (EK-14); RPY
/// (phi+pi, pi-theta, phit+pi) (the printed (phi-90, -theta, phit+90) is wrong, EK-9); RPR
/// (vt+pi, -lam, sig+pi). First and last angles (and the alternative's) wrapped to (-pi, pi].
///
/// Singular cases (extraction): when the middle axis aligns the first and last rotation axes
/// only the sum or the difference of the outer angles is determined. The last angle is set to
/// 0 and the determined combination assigned to the first; `singular` says which:
///   +1 only the sum is determined      RYR beta = 0, RPY theta = -pi/2, RPR lam = 0
///   -1 only the difference is determined RYR beta = pi, RPY theta = +pi/2, RPR lam = pi
///    0 regular
/// (EK-12, EK-13). A configuration is singular when the sine (RYR, RPR) or cosine (RPY) of the
/// middle angle, as read from R, is at most `singular_tol`.

#include <string>

#include <Eigen/Core>

namespace blocks::arm {

enum class EulerConvention { kRYR, kRPY, kRPR };

/// "ryr" | "rpy" | "rpr"; throws std::invalid_argument for anything else.
EulerConvention euler_convention(const std::string& name);
std::string euler_name(EulerConvention c);

/// Elementary rotations of SPEC 8.3.
Eigen::Matrix3d rot3_x(double a);
Eigen::Matrix3d rot3_y(double a);
Eigen::Matrix3d rot3_z(double a);

/// K-10, K-11, K-12 in closed form.
Eigen::Matrix3d euler_to_rotation(EulerConvention c, const Eigen::Vector3d& angles);

struct EulerAngles {
  Eigen::Vector3d angles;       ///< in the convention's range
  Eigen::Vector3d alternative;  ///< the other triple of the same matrix (regular cases)
  int singular = 0;             ///< +1 sum determined, -1 difference determined, 0 regular
};

/// Rotation -> angles by SPEC 8.3's extraction formulas.
EulerAngles rotation_to_euler(EulerConvention c, const Eigen::Matrix3d& R,
                              double singular_tol = 1e-9);

/// The alternative triple of `angles` (see above), outer angles wrapped to (-pi, pi].
Eigen::Vector3d alternative_triple(EulerConvention c, const Eigen::Vector3d& angles);

/// x wrapped to (-pi, pi].
double wrap_pi(double x);

}  // namespace blocks::arm

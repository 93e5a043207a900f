#pragma once
/// Math core of the industrial-arm library (Doc B, the KUKA KR C 125/2 chapter; SPEC 8.1,
/// 8.2): homogeneous transforms, the Denavit-Hartenberg link transform, chains of links, their
/// geometric Jacobian and a damped least-squares inverse kinematics. No blocks here: the
/// blocks of blocks/arm/ call these functions, and the tests check them on their own.
///
///   K-3  T = [R k; 0 0 0 1]                      make_transform
///   K-4  T^-1 = [R^T  -R^T k; 0 0 0 1]           invert_transform (not a general inverse)
///   K-5  cuboid a x b x c, columns P_0..P_7       cuboid
///   K-6  ^i_nT = prod_{k=i}^{n-1} ^k_{k+1}T        relative_transform
///   K-7  T(theta), T(b), T(a), T(alpha)          elementary (T(a) with last entry 1, EK-6)
///   K-8  ^i_{i+1}T = T(theta) T(b) T(a) T(alpha)  dh_link ((2,3) = -cos th sin al, EK-7)
///   K-9  ^0_nT = ^0_1T ^1_2T ... ^{n-1}_nT         forward
///
/// Joint values: theta_i = direction_i q_i + theta_off_i for a revolute joint (q_i the axis
/// value, e.g. KUKA's A_i; SPEC 8.6), d_i = direction_i q_i + d_i(table) for a prismatic one
/// (EK-4: the prismatic joint variable is the offset b_i = d_i). Radians and metres.
/// Chains have at most kMaxJoints joints, so that every per-step matrix lives on the stack.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace blocks::arm {

inline constexpr int kMaxJoints = 12;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;

/// K-3: T = [R k; 0 0 0 1].
Eigen::Matrix4d make_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& k);
/// K-4: T^-1 = [R^T, -R^T k; 0 0 0 1] (T must be a rigid transform; not checked).
Eigen::Matrix4d invert_transform(const Eigen::Matrix4d& T);
/// K-5: the cuboid a x b x c with its origin at P_0, columns P_0..P_7 (homogeneous, 4 x 8).
Eigen::Matrix<double, 4, 8> cuboid(double a, double b, double c);

/// K-7: the four elementary DH transforms.
Eigen::Matrix4d rot_z(double theta);    ///< T(theta), rotation about z
Eigen::Matrix4d trans_z(double b);      ///< T(b), translation along z
Eigen::Matrix4d trans_x(double a);      ///< T(a), translation along x (last entry 1, EK-6)
Eigen::Matrix4d rot_x(double alpha);    ///< T(alpha), rotation about x
/// K-8: ^i_{i+1}T = T(theta) T(b) T(a) T(alpha) in closed form (element (2,3) = -c_t s_a, EK-7).
Eigen::Matrix4d dh_link(double a, double alpha, double d, double theta);

enum class JointType { kRevolute, kPrismatic };

/// One row of a DH table (SPEC 8.6 columns). Angles in rad, lengths in m.
struct Joint {
  double a = 0.0;          ///< link length a_i [m]
  double alpha = 0.0;      ///< twist alpha_i [rad]
  double d = 0.0;          ///< offset d_i = b_i [m] (prismatic: offset added to direction q)
  double theta_off = 0.0;  ///< joint-angle offset [rad] (prismatic: the constant theta_i)
  double direction = 1.0;  ///< +1 or -1: theta_i = direction q_i + theta_off
  double lower = -1e300, upper = 1e300;  ///< limits of q_i [rad or m]
  JointType type = JointType::kRevolute;
};

using DhTable = std::vector<Joint>;

/// Check a table: 1..kMaxJoints joints, direction +-1, finite entries, lower <= upper.
/// Returns "" or what is wrong (with the 1-based joint number).
std::string check_table(const DhTable& table);

/// ^{i-1}_iT of joint i (0-based index j = i-1) at joint value q_j.
Eigen::Matrix4d link_transform(const Joint& joint, double q);

/// K-9: the flange pose ^0_nT. With `frames` (room for 16 n doubles: a column-major 4 x 4n
/// matrix), also every ^0_iT, i = 1..n, side by side; with `links`, every ^{i-1}_iT.
Eigen::Matrix4d forward(const DhTable& table, const Eigen::Ref<const Eigen::VectorXd>& q,
                        double* frames = nullptr, double* links = nullptr);

/// K-6: ^i_nT = prod_{k=i}^{n-1} ^k_{k+1}T from the link transforms (4 x 4m side by side,
/// block k = ^k_{k+1}T); 0 <= i < n <= m (EK-3).
Eigen::Matrix4d relative_transform(const Eigen::Ref<const Eigen::MatrixXd>& links, int i, int n);

/// Geometric Jacobian of the flange at q (6 x n): rows 1-3 dp/dq (base frame), rows 4-6 the
/// angular velocity per unit joint rate. Revolute: direction [z_{i-1} x (p - o_{i-1});
/// z_{i-1}]; prismatic: direction [z_{i-1}; 0].
Jacobian jacobian(const DhTable& table, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Orientation error of R against R_target as a rotation vector in the base frame:
/// log(R_target R^T) (angle in [0, pi] times the unit axis).
Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R);

struct IkOptions {
  double damping = 1e-3;          ///< lambda of dq = J^T (J J^T + lambda^2 I)^-1 e [m]
  int max_iterations = 100;
  double tol_position = 1e-11;    ///< m
  double tol_orientation = 1e-11; ///< rad
  double max_step = 0.2;          ///< largest joint change per iteration [rad or m]
};

struct IkResult {
  JointVector q;
  int iterations = 0;
  double position_error = 0.0;     ///< |p_target - p(q)| [m]
  double orientation_error = 0.0;  ///< angle of R_target R(q)^T [rad]
  bool converged = false;
};

/// Damped least-squares Newton on position and orientation from q_start; every iterate is
/// clamped to the joint limits. Never throws: the caller decides what non-convergence means.
IkResult solve_ik(const DhTable& table, const Eigen::Matrix4d& target,
                  const Eigen::Ref<const Eigen::VectorXd>& q_start, const IkOptions& options);

}  // namespace blocks::arm

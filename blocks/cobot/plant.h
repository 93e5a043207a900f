#pragma once
/// CobotPlant: the proposed kinematic plant of the pushed three-wheel cobot for chapter 7
/// (SPEC Appendix B, proposal P-7; Doc A gives no plant model). Non-slipping steered wheels,
/// one common size l (swash-plate coupling), the operator sets the speed.
///
///   q = [X, Y, l_u θ, l],   q̇ = [Ẋ, Ẏ, l_u θ̇, l̇]                         state, Appendix B
///   φ_i = θ + φ_i^C,   ψ_i = θ + α_i                          world steering / slide angles, S-70
///   A(q, φ) q̇ = 0,  row i: [−sin φ_i, cos φ_i, (l/l_u) cos(φ_i − ψ_i), sin(ψ_i − φ_i)]   B-1
///   w_j ∝ (−1)^j det(A without column j), |w| = 1, sign: T_ref · w_{1:3} > 0   null vector, App. B
///   λ = U_push / (T_ref · w_{1:3}),   q̇ = λ w                                 motion, App. B
///
/// B-1 is n_i · ṙ_i = 0 with n_i = [−sin φ_i, cos φ_i] and ṙ_i = [Ẋ, Ẏ] + l θ̇ e_t,i + l̇ e_r,i
/// (wheel i at r_i = [X, Y] + l e_r,i, eqs. (5.1), (5.2) / S-37, S-38). A is 3×4, so the robot
/// has one degree of freedom. Consequence used by the tests: T_ref · Ṙ = U_push exactly (the
/// push speed is the speed along the reference tangent, the sensed U of Appendix B); q̇ does
/// not depend on the sign chosen for w (λ w is invariant), the sign rule only fixes w itself.
///
/// Inputs: U_push (signed; negative: pulled back), φ_i^C, T_ref = T(ŝ) at the estimated arc
/// length. Outputs: R = q_{1:3}, l = q_4, Ṙ, l̇, φ_i = θ + φ_i^C, θ̇ = q̇_3 / l_u.
///
/// Parameters: alpha [rad] (3 module angles, default [−π/6, π/2, 7π/6], SPEC 5.1), l_u [m/rad]
/// (1), q0 = [X0, Y0, θ0, l0] (m, m, rad, m; required; the state starts at [X0, Y0, l_u θ0, l0]).
/// State "q" (4). l is free: the mechanism range l(β) ∈ [d_r − d_c, d_r + d_c] of the swash
/// plate (SPEC 2.2) is not enforced; the plant follows the steering it is given.
/// Feedthrough: R and l none (state only); phi from phi_c; R_dot, l_dot, theta_dot from all
/// three inputs. Singular cases throw std::domain_error (the engine names the block and stops
/// with partial results): |minors| < 1e-9 (A has rank < 3: the steering does not determine
/// one motion, e.g. l = 0 with parallel wheels) or |T_ref · w_{1:3}| <= 1e-9 |T_ref| (the
/// allowed motion is orthogonal to the push direction, so no finite λ gives the push speed).
/// Fixed-size Eigen types only; the calc functions do not allocate (except when throwing).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

namespace cobot {

/// A(q, φ) of B-1 for q = [X, Y, l_u θ, l] and body-frame steering angles φ^C.
Eigen::Matrix<double, 3, 4> plant_constraint(const Eigen::Vector4d& q, const Eigen::Vector3d& phi_c,
                                             const Eigen::Vector3d& alpha, double l_u);

/// Signed 3×3 minors w_j = (−1)^j det(A without column j), j = 0..3 (A w = 0, not normalised;
/// zero exactly when rank A < 3).
Eigen::Vector4d null_vector_minors(const Eigen::Matrix<double, 3, 4>& A);

struct PlantMotion {
  Eigen::Vector4d w;      ///< unit null vector of A with T_ref · w_{1:3} > 0
  double lambda = 0.0;    ///< U_push / (T_ref · w_{1:3})
  Eigen::Vector4d q_dot;  ///< λ w
};

/// The motion of Appendix B; throws std::domain_error in the singular cases listed above.
PlantMotion plant_motion(const Eigen::Vector4d& q, const Eigen::Vector3d& phi_c,
                         const Eigen::Vector3d& T_ref, double U_push, const Eigen::Vector3d& alpha,
                         double l_u);

}  // namespace cobot

class CobotPlant final : public engine::Block {
 public:
  /// q0 = [X0, Y0, θ0, l0] (θ0 in rad).
  CobotPlant(std::string id, const Eigen::VectorXd& q0, const Eigen::VectorXd& alpha,
             double l_u);

  const Eigen::Vector3d& alpha() const { return alpha_; }
  double l_u() const { return l_u_; }

  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;

 private:
  cobot::PlantMotion motion(const engine::Eval& ev) const;
  void calc_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_l(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_R_dot(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_l_dot(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_phi(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_theta_dot(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::Vector3d alpha_;
  double l_u_;
  engine::InputPort U_, phi_c_, T_ref_;
  engine::StateSlot q_;
};

}  // namespace blocks

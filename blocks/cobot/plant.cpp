#include "blocks/cobot/plant.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"
#include "engine/model/eval.h"

namespace blocks {
namespace cobot {
namespace {

constexpr double kRankTol = 1e-9;  // |minors| below this: rank A < 3
constexpr double kDirTol = 1e-9;   // |T_ref · w| <= kDirTol |T_ref|: motion orthogonal to push

std::string vec3(const Eigen::Vector3d& v) {
  return "[" + checks::num(v[0]) + ", " + checks::num(v[1]) + ", " + checks::num(v[2]) + "]";
}

}  // namespace

Eigen::Matrix<double, 3, 4> plant_constraint(const Eigen::Vector4d& q, const Eigen::Vector3d& phi_c,
                                             const Eigen::Vector3d& alpha, double l_u) {
  const double theta = q[2] / l_u, l = q[3];
  Eigen::Matrix<double, 3, 4> A;
  for (int i = 0; i < 3; ++i) {
    const double phi = theta + phi_c[i];  // φ_i = θ + φ_i^C, S-70
    const double psi = theta + alpha[i];  // ψ_i = θ + α_i
    // Row i of B-1: n_i · ṙ_i = 0.
    A.row(i) << -std::sin(phi), std::cos(phi), (l / l_u) * std::cos(phi - psi), std::sin(psi - phi);
  }
  return A;
}

Eigen::Vector4d null_vector_minors(const Eigen::Matrix<double, 3, 4>& A) {
  Eigen::Vector4d w;
  for (int j = 0; j < 4; ++j) {
    Eigen::Matrix3d M;
    for (int c = 0, k = 0; c < 4; ++c)
      if (c != j)
        M.col(k++) = A.col(c);
    w[j] = (j % 2 == 0 ? 1.0 : -1.0) * M.determinant();  // (−1)^j det(A without column j)
  }
  return w;
}

PlantMotion plant_motion(const Eigen::Vector4d& q, const Eigen::Vector3d& phi_c,
                         const Eigen::Vector3d& T_ref, double U_push, const Eigen::Vector3d& alpha,
                         double l_u) {
  const Eigen::Matrix<double, 3, 4> A = plant_constraint(q, phi_c, alpha, l_u);
  Eigen::Vector4d w = null_vector_minors(A);
  const double norm = w.norm();
  if (!(norm >= kRankTol))
    throw std::domain_error(
        "wheel constraints (B-1) have rank < 3 (|minors| = " + checks::num(norm) +
        " < 1e-9): the steering angles phi_c = " + vec3(phi_c) + " at l = " + checks::num(q[3]) +
        ", theta = " + checks::num(q[2] / l_u) + " do not determine one motion");
  w /= norm;
  double Tw = T_ref.dot(w.head<3>());
  if (!(std::abs(Tw) > kDirTol * T_ref.norm()))
    throw std::domain_error("the allowed motion w = [" + checks::num(w[0]) + ", " +
                            checks::num(w[1]) + ", " + checks::num(w[2]) + ", " +
                            checks::num(w[3]) + "] is orthogonal to T_ref = " + vec3(T_ref) +
                            " (T_ref . w = " + checks::num(Tw) +
                            "): no finite lambda gives the push speed (Appendix B)");
  if (Tw < 0.0) {  // sign of w: T_ref · w_{1:3} > 0
    w = -w;
    Tw = -Tw;
  }
  PlantMotion m;
  m.w = w;
  m.lambda = U_push / Tw;  // λ = U_push / (T_ref · w_{1:3})
  m.q_dot = m.lambda * w;  // q̇ = λ w
  return m;
}

}  // namespace cobot

const engine::BlockRegistration kCobotPlantRegistration{
    {.type = "CobotPlant",
     .category = "cobot",
     .summary = "Proposed kinematic plant of the pushed cobot (non-slipping steered wheels, "
                "common size l)",
     .params = {{"q0", "vector", "", "m, m, rad, m", "initial [X0 Y0 theta0 l0]",
                 "[0.4536 0.0113 0.0339 0.226]", "4 finite values"},
                {"alpha", "vector", "[-pi/6 pi/2 7*pi/6]", "rad", "module angles alpha_i", "",
                 "3 finite values"},
                {"l_u", "double", "1", "m/rad", "unit constant l_u", "", "> 0"}},
     .equation = "A(q, phi) qdot = 0 with row i [-sin phi_i, cos phi_i, (l/l_u) cos(phi_i - "
                 "psi_i), sin(psi_i - phi_i)]; w = unit null vector (signed 3x3 minors), "
                 "T_ref.w_{1:3} > 0; qdot = (U_push / T_ref.w_{1:3}) w",
     .reference = "SPEC Appendix B (P-7), B-1; eqs. (5.1), (5.2) / S-37, S-38; S-70",
     .notes = "State q = [X, Y, l_u theta, l] (4). R, l: no feedthrough; phi from phi_c; "
              "R_dot, l_dot, theta_dot from all inputs. l is free (mechanism range not "
              "enforced). Throws (run stops, block named) when rank A < 3 or the motion "
              "is orthogonal to T_ref."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const Eigen::VectorXd q0 = p.require<Eigen::VectorXd>("q0");
      const Eigen::VectorXd alpha = p.get<Eigen::VectorXd>("alpha");  // SPEC 5.1
      return std::make_unique<CobotPlant>(id, q0, alpha, p.get<double>("l_u"));
    }};

CobotPlant::CobotPlant(std::string id, const Eigen::VectorXd& q0, const Eigen::VectorXd& alpha,
                       double l_u)
    : Block(std::move(id), "CobotPlant"), l_u_(l_u) {
  if (q0.size() != 4)
    throw engine::ParameterError("q0", "expected 4 values [X0 Y0 theta0 l0] (m, m, rad, m), got " +
                                           std::to_string(q0.size()));
  checks::finite("q0", Eigen::MatrixXd(q0));
  if (alpha.size() != 3)
    throw engine::ParameterError(
        "alpha", "expected 3 module angles [rad], got " + std::to_string(alpha.size()) + " values");
  checks::finite("alpha", Eigen::MatrixXd(alpha));
  if (!(l_u_ > 0.0) || !std::isfinite(l_u_))
    throw engine::ParameterError(
        "l_u", "expected a finite unit constant l_u > 0 m/rad, got " + checks::num(l_u_));
  alpha_ = alpha;
  U_ = declare_input("U_push", engine::Shape::scalar(), "m/s", "signed push speed");
  phi_c_ = declare_input("phi_c", engine::Shape::vector(3), "rad",
                         "body-frame steering angles phi_i^C");
  T_ref_ = declare_input("T_ref", engine::Shape::vector(3), "-",
                         "reference tangent T(s_hat): sign of w, speed scale");
  Eigen::VectorXd x0 = q0;
  x0[2] = l_u_ * q0[2];  // state R_3 = l_u θ
  q_ = declare_state("q", std::move(x0));
  declare_output("R", engine::Shape::vector(3), &CobotPlant::calc_R, engine::kNoFeedthrough, "m",
                 "[X, Y, l_u theta] (state)");
  declare_output("l", engine::Shape::scalar(), &CobotPlant::calc_l, engine::kNoFeedthrough, "m",
                 "resize distance l (state)");
  declare_output("R_dot", engine::Shape::vector(3), &CobotPlant::calc_R_dot,
                 engine::Feedthrough::all(), "m/s", "dR/dt");
  declare_output("l_dot", engine::Shape::scalar(), &CobotPlant::calc_l_dot,
                 engine::Feedthrough::all(), "m/s", "dl/dt");
  declare_output("phi", engine::Shape::vector(3), &CobotPlant::calc_phi, {phi_c_}, "rad",
                 "world steering angles theta + phi_i^C");
  declare_output("theta_dot", engine::Shape::scalar(), &CobotPlant::calc_theta_dot,
                 engine::Feedthrough::all(), "rad/s", "dtheta/dt");
}

cobot::PlantMotion CobotPlant::motion(const engine::Eval& ev) const {
  const Eigen::Vector4d q = ev.state(q_);
  const Eigen::Vector3d phi_c = ev.input(phi_c_), T = ev.input(T_ref_);
  return cobot::plant_motion(q, phi_c, T, ev.input(U_)[0], alpha_, l_u_);
}

void CobotPlant::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  xdot = motion(ev).q_dot;  // q̇ = λ w, Appendix B
}

void CobotPlant::calc_R(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.state(q_).head<3>();  // R_c = q_{1:3}
}

void CobotPlant::calc_l(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.state(q_)[3];  // l_c = q_4
}

void CobotPlant::calc_R_dot(const engine::Eval& ev, engine::VectorRef y) const {
  y = motion(ev).q_dot.head<3>();  // Ṙ_c = q̇_{1:3}
}

void CobotPlant::calc_l_dot(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = motion(ev).q_dot[3];
}

void CobotPlant::calc_phi(const engine::Eval& ev, engine::VectorRef y) const {
  const double theta = ev.state(q_)[2] / l_u_;
  y = ev.input(phi_c_).array() + theta;  // φ_i = θ + φ_i^C, S-70
}

void CobotPlant::calc_theta_dot(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = motion(ev).q_dot[2] / l_u_;  // θ̇_c = q̇_3 / l_u
}

}  // namespace blocks

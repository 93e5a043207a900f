#include "blocks/arm/kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace blocks::arm {

Eigen::Matrix4d make_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& k) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  // K-3
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = k;
  return T;
}

Eigen::Matrix4d invert_transform(const Eigen::Matrix4d& T) {
  const Eigen::Matrix3d Rt = T.topLeftCorner<3, 3>().transpose();
  return make_transform(Rt, -Rt * T.topRightCorner<3, 1>());  // K-4
}

Eigen::Matrix<double, 4, 8> cuboid(double a, double b, double c) {
  Eigen::Matrix<double, 4, 8> P;  // K-5, columns P_0..P_7
  P << 0, 0, a, a, 0, 0, a, a,  //
      0, b, b, 0, 0, b, b, 0,   //
      0, 0, 0, 0, c, c, c, c,   //
      1, 1, 1, 1, 1, 1, 1, 1;
  return P;
}

Eigen::Matrix4d rot_z(double theta) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  // T(theta), K-7
  const double c = std::cos(theta), s = std::sin(theta);
  T(0, 0) = c;
  T(0, 1) = -s;
  T(1, 0) = s;
  T(1, 1) = c;
  return T;
}

Eigen::Matrix4d trans_z(double b) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  // T(b), K-7
  T(2, 3) = b;
  return T;
}

Eigen::Matrix4d trans_x(double a) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  // T(a), K-7: last entry 1 (EK-6)
  T(0, 3) = a;
  return T;
}

Eigen::Matrix4d rot_x(double alpha) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  // T(alpha), K-7
  const double c = std::cos(alpha), s = std::sin(alpha);
  T(1, 1) = c;
  T(1, 2) = -s;
  T(2, 1) = s;
  T(2, 2) = c;
  return T;
}

Eigen::Matrix4d dh_link(double a, double alpha, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d T;  // K-8, corrected reading: element (2,3) = -cos(theta) sin(alpha), EK-7
  T << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0, sa, ca, d,                    //
      0, 0, 0, 1;
  return T;
}

std::string check_table(const DhTable& table) {
  if (table.empty() || static_cast<int>(table.size()) > kMaxJoints)
    return "expected 1.." + std::to_string(kMaxJoints) + " joints, got " +
           std::to_string(table.size());
  for (std::size_t j = 0; j < table.size(); ++j) {
    const Joint& J = table[j];
    const std::string at = "joint " + std::to_string(j + 1) + ": ";
    for (double v : {J.a, J.alpha, J.d, J.theta_off})
      if (!std::isfinite(v)) return at + "expected finite a, alpha, d, theta_off";
    if (J.direction != 1.0 && J.direction != -1.0) {
      std::ostringstream os;
      os << at << "expected direction +1 or -1, got " << J.direction;
      return os.str();
    }
    if (std::isnan(J.lower) || std::isnan(J.upper) || !(J.lower <= J.upper)) {
      std::ostringstream os;
      os << at << "expected lower <= upper limit, got [" << J.lower << ", " << J.upper << "]";
      return os.str();
    }
  }
  return "";
}

Eigen::Matrix4d link_transform(const Joint& J, double q) {
  if (J.type == JointType::kRevolute)
    return dh_link(J.a, J.alpha, J.d, J.direction * q + J.theta_off);  // theta_i variable
  return dh_link(J.a, J.alpha, J.direction * q + J.d, J.theta_off);    // b_i variable, EK-4
}

Eigen::Matrix4d forward(const DhTable& table, const Eigen::Ref<const Eigen::VectorXd>& q,
                        double* frames, double* links) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (std::size_t j = 0; j < table.size(); ++j) {
    const Eigen::Matrix4d L = link_transform(table[j], q[static_cast<Eigen::Index>(j)]);
    T = T * L;  // K-9: ^0_iT = ^0_{i-1}T ^{i-1}_iT
    if (frames) Eigen::Map<Eigen::Matrix4d>(frames + 16 * j) = T;
    if (links) Eigen::Map<Eigen::Matrix4d>(links + 16 * j) = L;
  }
  return T;
}

Eigen::Matrix4d relative_transform(const Eigen::Ref<const Eigen::MatrixXd>& links, int i, int n) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int k = i; k < n; ++k) T = T * links.block<4, 4>(0, 4 * k);  // K-6 (EK-3)
  return T;
}

Jacobian jacobian(const DhTable& table, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = static_cast<int>(table.size());
  Eigen::Matrix<double, 4, 4 * kMaxJoints> frames;
  const Eigen::Matrix4d T = forward(table, q, frames.data());
  const Eigen::Vector3d p = T.topRightCorner<3, 1>();
  Jacobian J(6, n);
  for (int j = 0; j < n; ++j) {
    // Joint j+1 moves about / along z of frame j (the base frame for j = 0).
    Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), o = Eigen::Vector3d::Zero();
    if (j > 0) {
      z = frames.block<3, 1>(0, 4 * (j - 1) + 2);
      o = frames.block<3, 1>(0, 4 * (j - 1) + 3);
    }
    const double s = table[j].direction;
    if (table[j].type == JointType::kRevolute) {
      J.block<3, 1>(0, j) = s * z.cross(p - o);
      J.block<3, 1>(3, j) = s * z;
    } else {
      J.block<3, 1>(0, j) = s * z;
      J.block<3, 1>(3, j).setZero();
    }
  }
  return J;
}

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(R_target * R.transpose()));
  return aa.angle() * aa.axis();
}

namespace {

struct PoseError {
  Eigen::Matrix<double, 6, 1> e;
  double position = 0.0, orientation = 0.0;
};

PoseError pose_error(const DhTable& table, const Eigen::Matrix4d& target, const JointVector& q) {
  const Eigen::Matrix4d T = forward(table, q);
  PoseError pe;
  pe.e.head<3>() = target.topRightCorner<3, 1>() - T.topRightCorner<3, 1>();
  pe.e.tail<3>() = orientation_error(target.topLeftCorner<3, 3>(), T.topLeftCorner<3, 3>());
  pe.position = pe.e.head<3>().norm();
  pe.orientation = pe.e.tail<3>().norm();
  return pe;
}

void clamp_to_limits(const DhTable& table, JointVector& q) {
  for (Eigen::Index j = 0; j < q.size(); ++j)
    q[j] = std::clamp(q[j], table[j].lower, table[j].upper);
}

}  // namespace

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's SSE loads for the fixed-capacity
// JointVector dq (every element is assigned by the product); silenced here only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
IkResult solve_ik(const DhTable& table, const Eigen::Matrix4d& target,
                  const Eigen::Ref<const Eigen::VectorXd>& q_start, const IkOptions& opt) {
  IkResult r;
  r.q = q_start;
  clamp_to_limits(table, r.q);
  PoseError pe = pose_error(table, target, r.q);
  const double lambda2 = opt.damping * opt.damping;
  for (int it = 0;; ++it) {
    r.iterations = it;
    r.position_error = pe.position;
    r.orientation_error = pe.orientation;
    if (pe.position <= opt.tol_position && pe.orientation <= opt.tol_orientation) {
      r.converged = true;
      return r;
    }
    if (it == opt.max_iterations) return r;
    // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e.
    const Jacobian J = jacobian(table, r.q);
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> y = A.ldlt().solve(pe.e);
    JointVector dq = J.transpose() * y;
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > opt.max_step) dq *= opt.max_step / biggest;
    // Backtrack while the error grows (far from the solution, or against a joint limit).
    const double norm0 = pe.e.norm();
    JointVector q_new = r.q + dq;
    clamp_to_limits(table, q_new);
    PoseError pe_new = pose_error(table, target, q_new);
    for (int half = 0; half < 20 && !(pe_new.e.norm() < norm0); ++half) {
      dq *= 0.5;
      q_new = r.q + dq;
      clamp_to_limits(table, q_new);
      pe_new = pose_error(table, target, q_new);
    }
    r.q = q_new;
    pe = pe_new;
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace blocks::arm

#include "blocks/cobot/wheel_geometry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace blocks::cobot {
namespace {

double require_positive_l_u(double l_u, const char* who) {
  if (!(l_u > 0.0) || !std::isfinite(l_u)) {
    std::ostringstream msg;
    msg << who << ": unit constant l_u must be finite and > 0 [m/rad], got " << l_u;
    throw std::invalid_argument(msg.str());
  }
  return l_u;
}

}  // namespace

WheelGeometry::~WheelGeometry() = default;

// ---------------------------------------------------------------------------------------------
// PrototypeGeometry

PrototypeGeometry::PrototypeGeometry(double l_u)
    : l_u_(require_positive_l_u(l_u, "PrototypeGeometry")) {}

Eigen::Vector2d PrototypeGeometry::position(const Eigen::Vector3d& R,
                                            const Eigen::Vector2d& E) const {
  const double psi = R(2) / l_u_ + E(1);  // psi_i = theta + alpha_i, SPEC 2.1
  return {R(0) + E(0) * std::cos(psi),    // x_i, eq. (5.1) / S-37
          R(1) + E(0) * std::sin(psi)};   // y_i, eq. (5.2) / S-38
}

WheelDerivatives PrototypeGeometry::eval(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const {
  const double l = E(0);
  const double psi = R(2) / l_u_ + E(1);  // psi_i = theta + alpha_i, SPEC 2.1
  const double c = std::cos(psi);
  const double s_ = std::sin(psi);
  const double lu = l_u_;

  WheelDerivatives w;
  w.r << R(0) + l * c, R(1) + l * s_;  // r_i, eqs. (5.1), (5.2) / S-37, S-38

  w.J_R << 1.0, 0.0, -l * s_ / lu,  // J_i(R), eqs. (5.3)-(5.8)
      0.0, 1.0, l * c / lu;
  w.J_E << c, -l * s_,  // J_i(E), eqs. (5.9)-(5.12)
      s_, l * c;

  w.H_xR.setZero();
  w.H_xR(2, 2) = -l * c / (lu * lu);  // H_ix(R), eqs. (5.13)-(5.21)
  w.H_yR.setZero();
  w.H_yR(2, 2) = -l * s_ / (lu * lu);  // H_iy(R), eqs. (5.22)-(5.30)

  w.H_xRE << 0.0, 0.0, -s_ / lu,  // H_ix(R,E), eqs. (5.43)-(5.48)
      0.0, 0.0, -l * c / lu;
  w.H_yRE << 0.0, 0.0, c / lu,  // H_iy(R,E), eqs. (5.53)-(5.58)
      0.0, 0.0, -l * s_ / lu;

  w.H_xE << 0.0, -s_,  // H_ix(E), eqs. (5.49)-(5.52)
      -s_, -l * c;
  w.H_yE << 0.0, c,  // H_iy(E), eqs. (5.59)-(5.62)
      c, -l * s_;
  return w;
}

std::string PrototypeGeometry::name() const {
  std::ostringstream out;
  out << "prototype(l_u=" << l_u_ << ")";
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// OffsetGeometry (derivation in the header)

OffsetGeometry::OffsetGeometry(double d, double l_u)
    : d_(d), l_u_(require_positive_l_u(l_u, "OffsetGeometry")) {
  if (!std::isfinite(d)) {
    throw std::invalid_argument("OffsetGeometry: offset d must be finite [m]");
  }
}

Eigen::Vector2d OffsetGeometry::position(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const {
  const double psi = R(2) / l_u_ + E(1);  // psi_i = theta + alpha_i
  const double c = std::cos(psi);
  const double s_ = std::sin(psi);
  return {R(0) + E(0) * c - d_ * s_,   // x_i = X + l e_r,x + d e_t,x
          R(1) + E(0) * s_ + d_ * c};  // y_i = Y + l e_r,y + d e_t,y
}

WheelDerivatives OffsetGeometry::eval(const Eigen::Vector3d& R, const Eigen::Vector2d& E) const {
  const double l = E(0);
  const double psi = R(2) / l_u_ + E(1);  // psi_i = theta + alpha_i
  const double c = std::cos(psi);
  const double s_ = std::sin(psi);
  const double lu = l_u_;
  const double p_x = -l * s_ - d_ * c;  // dx/dpsi
  const double p_y = l * c - d_ * s_;   // dy/dpsi
  const double q_x = -l * c + d_ * s_;  // d2x/dpsi2
  const double q_y = -l * s_ - d_ * c;  // d2y/dpsi2

  WheelDerivatives w;
  w.r << R(0) + l * c - d_ * s_, R(1) + l * s_ + d_ * c;  // r_i = [X, Y] + l e_r + d e_t

  w.J_R << 1.0, 0.0, p_x / lu,  // J_i(R), eq. (4.4)
      0.0, 1.0, p_y / lu;
  w.J_E << c, p_x,  // J_i(E), eq. (4.5)
      s_, p_y;

  w.H_xR.setZero();
  w.H_xR(2, 2) = q_x / (lu * lu);  // H_ix(R)
  w.H_yR.setZero();
  w.H_yR(2, 2) = q_y / (lu * lu);  // H_iy(R)

  w.H_xRE << 0.0, 0.0, -s_ / lu,  // H_ix(R,E)
      0.0, 0.0, q_x / lu;
  w.H_yRE << 0.0, 0.0, c / lu,  // H_iy(R,E)
      0.0, 0.0, q_y / lu;

  w.H_xE << 0.0, -s_,  // H_ix(E)
      -s_, q_x;
  w.H_yE << 0.0, c,  // H_iy(E)
      c, q_y;
  return w;
}

std::string OffsetGeometry::name() const {
  std::ostringstream out;
  out << "offset(d=" << d_ << ", l_u=" << l_u_ << ")";
  return out.str();
}

}  // namespace blocks::cobot

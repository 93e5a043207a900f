#include "blocks/arm/euler.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace blocks::arm {

namespace {
constexpr double kPi = std::numbers::pi;
}

EulerConvention euler_convention(const std::string& name) {
  if (name == "ryr") return EulerConvention::kRYR;
  if (name == "rpy") return EulerConvention::kRPY;
  if (name == "rpr") return EulerConvention::kRPR;
  throw std::invalid_argument("expected convention 'ryr' (roll-yaw-roll z-x'-z''), 'rpy' "
                              "(roll-pitch-yaw z-y'-x'') or 'rpr' (roll-pitch-roll z-y'-z''), "
                              "got '" + name + "'");
}

std::string euler_name(EulerConvention c) {
  switch (c) {
    case EulerConvention::kRYR: return "ryr";
    case EulerConvention::kRPY: return "rpy";
    case EulerConvention::kRPR: return "rpr";
  }
  return "?";
}

Eigen::Matrix3d rot3_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Eigen::Matrix3d rot3_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Eigen::Matrix3d rot3_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

double wrap_pi(double x) {
  const double w = x - 2.0 * kPi * std::round(x / (2.0 * kPi));  // SPEC 0.3
  return w <= -kPi ? w + 2.0 * kPi : w;
}

Eigen::Matrix3d euler_to_rotation(EulerConvention conv, const Eigen::Vector3d& q) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c3 = std::cos(q[2]), s3 = std::sin(q[2]);
  Eigen::Matrix3d R;
  switch (conv) {
    case EulerConvention::kRYR:  // K-10: (alpha, beta, gamma)
      R << c1 * c3 - s1 * c2 * s3, -c1 * s3 - s1 * c2 * c3, s1 * s2,  //
          s1 * c3 + c1 * c2 * s3, -s1 * s3 + c1 * c2 * c3, -c1 * s2,   //
          s2 * s3, s2 * c3, c2;
      break;
    case EulerConvention::kRPY:  // K-11: (phi, theta, phit)
      R << c1 * c2, c1 * s2 * s3 - s1 * c3, c1 * s2 * c3 + s1 * s3,  //
          s1 * c2, s1 * s2 * s3 + c1 * c3, s1 * s2 * c3 - c1 * s3,    //
          -s2, c2 * s3, c2 * c3;
      break;
    case EulerConvention::kRPR:  // K-12: (vt, lam, sig), EK-10
      R << c1 * c2 * c3 - s1 * s3, -c1 * c2 * s3 - s1 * c3, c1 * s2,  //
          s1 * c2 * c3 + c1 * s3, -s1 * c2 * s3 + c1 * c3, s1 * s2,    //
          -s2 * c3, s2 * s3, c2;
      break;
  }
  return R;
}

Eigen::Vector3d alternative_triple(EulerConvention c, const Eigen::Vector3d& q) {
  switch (c) {
    case EulerConvention::kRYR:  // (alpha+pi, -beta, gamma+pi), EK-14
      return {wrap_pi(q[0] + kPi), -q[1], wrap_pi(q[2] + kPi)};
    case EulerConvention::kRPY:  // (phi+pi, pi-theta, phit+pi), corrected reading EK-9
      return {wrap_pi(q[0] + kPi), wrap_pi(kPi - q[1]), wrap_pi(q[2] + kPi)};
    case EulerConvention::kRPR:  // (vt+pi, -lam, sig+pi), SPEC 8.3 K-12
      return {wrap_pi(q[0] + kPi), -q[1], wrap_pi(q[2] + kPi)};
  }
  return q;
}

EulerAngles rotation_to_euler(EulerConvention c, const Eigen::Matrix3d& R, double tol) {
  // r_ij of SPEC 8.3 is R(i-1, j-1).
  EulerAngles out;
  Eigen::Vector3d& q = out.angles;
  switch (c) {
    case EulerConvention::kRYR: {  // K-10 extraction
      const double sb = std::hypot(R(2, 0), R(2, 1));
      q[1] = std::atan2(sb, R(2, 2));  // beta in [0, pi]
      if (sb <= tol) {
        out.singular = R(2, 2) > 0.0 ? +1 : -1;  // beta = 0: alpha+gamma; beta = pi: alpha-gamma
        q[0] = std::atan2(R(1, 0), R(0, 0));
        q[2] = 0.0;
      } else {
        q[0] = std::atan2(R(0, 2), -R(1, 2));
        q[2] = std::atan2(R(2, 0), R(2, 1));
      }
      break;
    }
    case EulerConvention::kRPY: {  // K-11 extraction
      const double ct = std::hypot(R(0, 0), R(1, 0));
      q[1] = std::atan2(-R(2, 0), ct);  // theta in [-pi/2, pi/2]
      if (ct <= tol) {
        q[2] = 0.0;
        if (R(2, 0) < 0.0) {  // theta = +pi/2: phit - phi = atan2(r12, r22)
          out.singular = -1;
          q[0] = -std::atan2(R(0, 1), R(1, 1));
        } else {  // theta = -pi/2: phit + phi = atan2(-r12, r22)
          out.singular = +1;
          q[0] = std::atan2(-R(0, 1), R(1, 1));
        }
      } else {
        q[0] = std::atan2(R(1, 0), R(0, 0));
        q[2] = std::atan2(R(2, 1), R(2, 2));
      }
      break;
    }
    case EulerConvention::kRPR: {  // K-12 extraction
      const double sl = std::hypot(R(0, 2), R(1, 2));
      q[1] = std::atan2(sl, R(2, 2));  // lam in [0, pi]
      q[2] = 0.0;
      if (sl <= tol) {
        if (R(2, 2) > 0.0) {  // lam = 0: vt + sig = atan2(r21, r11)
          out.singular = +1;
          q[0] = std::atan2(R(1, 0), R(0, 0));
        } else {  // lam = pi: vt - sig = atan2(-r21, -r11) (corrected (3,3) = -1, EK-11)
          out.singular = -1;
          q[0] = std::atan2(-R(1, 0), -R(0, 0));
        }
      } else {
        q[0] = std::atan2(R(1, 2), R(0, 2));
        q[2] = std::atan2(R(2, 1), -R(2, 0));
      }
      break;
    }
  }
  out.alternative = alternative_triple(c, q);
  return out;
}

}  // namespace blocks::arm

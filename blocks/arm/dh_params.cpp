#include "blocks/arm/dh_params.h"

#include <limits>
#include <numbers>

namespace blocks::arm {

const engine::ParamDoc& dh_param_doc() {
  static const engine::ParamDoc doc{
      "dh", "matrix", "", "m, angle",
      "DH table, one row per joint: [a alpha d theta_off direction lower upper] (a, d in m; "
      "alpha, theta_off and revolute limits in `angles`; direction +1/-1: theta = direction q + "
      "theta_off; prismatic: d = direction q + d). 5 columns: no limits",
      "[0.41 -pi/2 0.865 0 -1 -3.2 3.2; 1 0 0 0 1 -2.2 0.05]"};
  return doc;
}

const engine::ParamDoc& joints_param_doc() {
  static const engine::ParamDoc doc{
      "joints", "string", "(all R)", "-",
      "joint types, one letter per row: R revolute, P prismatic", ""};
  return doc;
}

const engine::ParamDoc& angles_param_doc() {
  static const engine::ParamDoc doc{"angles", "string", "rad", "-",
                                    "unit of the angles in the table and joint parameters: rad "
                                    "| deg (radians inside; signals are always in rad)",
                                    "", "rad | deg"};
  return doc;
}

const char* const kDhEquation =
    "^{i-1}_iT = T(theta_i) T(d_i) T(a_i) T(alpha_i) = [c_t, -s_t c_a, s_t s_a, a c_t; s_t, "
    "c_t c_a, -c_t s_a, a s_t; 0, s_a, c_a, d; 0 0 0 1]; ^0_nT = ^0_1T ... ^{n-1}_nT";

double angle_unit(engine::Attributes& p) {
  const std::string a = p.get<std::string>("angles");
  if (a == "rad") return 1.0;
  if (a == "deg") return std::numbers::pi / 180.0;
  throw engine::ParameterError("angles", "expected 'rad' or 'deg', got '" + a + "'");
}

DhTable read_dh_table(engine::Attributes& p, double unit) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd m = p.require<Eigen::MatrixXd>("dh");
  if (m.cols() == 1 && (m.rows() == 7 || m.rows() == 5)) m.transposeInPlace();  // one row "[...]"
  if (m.cols() != 7 && m.cols() != 5)
    throw engine::ParameterError(
        "dh", "expected one row per joint with 7 columns [a alpha d theta_off direction lower "
              "upper] (or 5, without limits), got " + std::to_string(m.rows()) + " x " +
                  std::to_string(m.cols()));
  // Absent: one R per row of dh (the fallback follows from the table, documented "(all R)").
  const std::string joints = p.get<std::string>("joints", std::string(m.rows(), 'R'));
  if (static_cast<Eigen::Index>(joints.size()) != m.rows() ||
      joints.find_first_not_of("RP") != std::string::npos)
    throw engine::ParameterError("joints", "expected one letter R (revolute) or P (prismatic) "
                                           "per row of dh (" + std::to_string(m.rows()) +
                                               "), got '" + joints + "'");
  DhTable t(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index j = 0; j < m.rows(); ++j) {
    Joint& J = t[j];
    J.type = joints[j] == 'R' ? JointType::kRevolute : JointType::kPrismatic;
    J.a = m(j, 0);
    J.alpha = m(j, 1) * unit;
    J.d = m(j, 2);
    J.theta_off = m(j, 3) * unit;
    J.direction = m(j, 4);
    const double lim = J.type == JointType::kRevolute ? unit : 1.0;
    J.lower = m.cols() == 7 ? m(j, 5) * lim : -inf;
    J.upper = m.cols() == 7 ? m(j, 6) * lim : inf;
  }
  return t;
}

Eigen::VectorXd joint_values_in_rad(const DhTable& t, Eigen::VectorXd q, double unit) {
  for (Eigen::Index j = 0; j < q.size() && j < static_cast<Eigen::Index>(t.size()); ++j)
    if (t[j].type == JointType::kRevolute) q[j] *= unit;
  return q;
}

}  // namespace blocks::arm

// Registry entries (documentation + XML factory) of the industrial-arm library (Doc B, the
// KUKA KR C 125/2 chapter; SPEC section 8, formulas K-1..K-15, errata EK-1..EK-18, the
// Fig 2.14 pipeline of SPEC 4.14 / 8.5 and the provisional KR 125 table of SPEC 8.6).

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include "blocks/arm/dh_chain.h"
#include "blocks/arm/drives.h"
#include "blocks/arm/euler_blocks.h"
#include "blocks/arm/trajectory.h"
#include "blocks/arm/transforms.h"
#include "blocks/register_all.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

using engine::Attributes;
using engine::ParamDoc;
using engine::PortDoc;
using Made = std::unique_ptr<engine::Block>;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

PortDoc port(std::string name, std::string dir, std::string size, std::string unit,
             std::string what) {
  return {std::move(name), std::move(dir), std::move(size), std::move(unit), std::move(what)};
}

// The angle unit of a block's table and joint parameters: radians inside.
double angle_unit(Attributes& p) {
  const std::string a = p.get<std::string>("angles", "rad");
  if (a == "rad") return 1.0;
  if (a == "deg") return kDeg;
  throw engine::ParameterError("angles", "expected 'rad' or 'deg', got '" + a + "'");
}

// dh = n x 7 [a alpha d theta_off direction lower upper] or n x 5 (no limits); joints = "RRP..".
arm::DhTable read_table(Attributes& p, double unit) {
  Eigen::MatrixXd m = p.require<Eigen::MatrixXd>("dh");
  if (m.cols() == 1 && (m.rows() == 7 || m.rows() == 5)) m.transposeInPlace();  // one row "[...]"
  if (m.cols() != 7 && m.cols() != 5)
    throw engine::ParameterError(
        "dh", "expected one row per joint with 7 columns [a alpha d theta_off direction lower "
              "upper] (or 5, without limits), got " + std::to_string(m.rows()) + " x " +
                  std::to_string(m.cols()));
  const std::string joints = p.get<std::string>("joints", std::string(m.rows(), 'R'));
  if (static_cast<Eigen::Index>(joints.size()) != m.rows() ||
      joints.find_first_not_of("RP") != std::string::npos)
    throw engine::ParameterError("joints", "expected one letter R (revolute) or P (prismatic) "
                                           "per row of dh (" + std::to_string(m.rows()) +
                                               "), got '" + joints + "'");
  arm::DhTable t(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index j = 0; j < m.rows(); ++j) {
    arm::Joint& J = t[j];
    J.type = joints[j] == 'R' ? arm::JointType::kRevolute : arm::JointType::kPrismatic;
    J.a = m(j, 0);
    J.alpha = m(j, 1) * unit;
    J.d = m(j, 2);
    J.theta_off = m(j, 3) * unit;
    J.direction = m(j, 4);
    const double lim = J.type == arm::JointType::kRevolute ? unit : 1.0;
    J.lower = m.cols() == 7 ? m(j, 5) * lim : -kInf;
    J.upper = m.cols() == 7 ? m(j, 6) * lim : kInf;
  }
  return t;
}

// Joint values in the table's unit (angles for revolute joints) -> rad, m.
Eigen::VectorXd joint_values(const arm::DhTable& t, Eigen::VectorXd q, double unit) {
  for (Eigen::Index j = 0; j < q.size() && j < static_cast<Eigen::Index>(t.size()); ++j)
    if (t[j].type == arm::JointType::kRevolute) q[j] *= unit;
  return q;
}

const ParamDoc kDh{"dh", "matrix", "", "m, angle",
                   "DH table, one row per joint: [a alpha d theta_off direction lower upper] "
                   "(a, d in m; alpha, theta_off and revolute limits in `angles`; direction +1/-1: "
                   "theta = direction q + theta_off; prismatic: d = direction q + d). 5 columns: "
                   "no limits",
                   "[0.41 -pi/2 0.865 0 -1 -3.2 3.2; 1 0 0 0 1 -2.2 0.05]"};
const ParamDoc kJoints{"joints", "string", "all R", "-",
                       "joint types, one letter per row: R revolute, P prismatic", ""};
const ParamDoc kAngles{"angles", "string", "rad", "-",
                       "unit of the angles in the table and joint parameters: rad | deg (radians "
                       "inside; signals are always in rad)",
                       ""};
const char* kDhEquation =
    "^{i-1}_iT = T(theta_i) T(d_i) T(a_i) T(alpha_i) = [c_t, -s_t c_a, s_t s_a, a c_t; s_t, "
    "c_t c_a, -c_t s_a, a s_t; 0, s_a, c_a, d; 0 0 0 1]; ^0_nT = ^0_1T ... ^{n-1}_nT";

Made make_chain(const std::string& id, Attributes& p) {
  const double unit = angle_unit(p);
  arm::DhTable t = read_table(p, unit);
  arm::DhChain::Outputs o;
  o.frames = p.get<bool>("frames", false);
  o.links = p.get<bool>("links", false);
  o.jacobian = p.get<bool>("jacobian", false);
  return std::make_unique<arm::DhChain>(id, std::move(t), o);
}

Made make_storage(const std::string& id, Attributes& p) {
  const double unit = angle_unit(p);
  const arm::DhTable t = read_table(p, unit);
  const Eigen::VectorXd qs = joint_values(t, p.require<Eigen::VectorXd>("q_start"), unit);
  const Eigen::VectorXd qe = joint_values(t, p.require<Eigen::VectorXd>("q_end"), unit);
  return std::make_unique<arm::CartesianPointStorage>(id, t, qs, qe);
}

Made make_ik(const std::string& id, Attributes& p) {
  const double unit = angle_unit(p);
  arm::DhTable t = read_table(p, unit);
  const Eigen::VectorXd q0 = joint_values(t, p.require<Eigen::VectorXd>("q0"), unit);
  arm::IkOptions o;
  o.damping = p.get<double>("damping", o.damping);
  o.max_iterations = p.get<int>("max_iterations", o.max_iterations);
  o.tol_position = p.get<double>("tol_position", o.tol_position);
  o.tol_orientation = p.get<double>("tol_orientation", o.tol_orientation);
  o.max_step = p.get<double>("max_step", o.max_step);
  const double period = p.get<double>("period", 0.001);
  return std::make_unique<arm::InverseKinematics>(id, std::move(t), q0, o, period);
}

Made make_trajectory(const std::string& id, Attributes& p, arm::PolyTrajectory::Kind kind) {
  using T = arm::PolyTrajectory;
  T::Params q;
  q.kind = kind;
  std::istringstream names(p.get<std::string>("ports", ""));
  for (std::string w; names >> w;) {
    int k = 0;
    while (k < T::kNumValues && w != T::kNames[k]) ++k;
    if (k == T::kNumValues || (kind == T::Kind::kCubic && (k == T::kA0 || k == T::kAf)))
      throw engine::ParameterError(
          "ports", "unknown boundary value '" + w + "' (known: q0 qf v0 vf " +
                       (kind == T::Kind::kQuintic ? "a0 af " : "") + "tf)");
    q.port[k] = true;
  }
  for (int k = 0; k < T::kNumValues; ++k) {
    if (kind == T::Kind::kCubic && (k == T::kA0 || k == T::kAf)) {
      q.value[k] = Eigen::VectorXd::Zero(1);
      continue;
    }
    const std::string name = T::kNames[k];
    if (q.port[k]) {
      if (p.has(name))
        throw engine::ParameterError(name, "'" + name + "' is listed in ports and given as a "
                                                        "parameter: give it one way");
      continue;
    }
    const bool required = k == T::kQ0 || k == T::kQf || k == T::kTf;
    q.value[k] = required ? p.require<Eigen::VectorXd>(name)
                          : p.get<Eigen::VectorXd>(name, Eigen::VectorXd::Zero(1));
  }
  q.t0 = p.get<double>("t0", 0.0);
  return std::make_unique<T>(id, std::move(q));
}

std::vector<ParamDoc> trajectory_params(bool quintic) {
  std::vector<ParamDoc> d = {
      {"q0", "vector", "", "rad or m", "start value per coordinate (unless in ports)", "[0 1]"},
      {"qf", "vector", "", "rad or m", "end value per coordinate (unless in ports)", "[1 3]"},
      {"tf", "double", "", "s", "move time tf > 0 (unless in ports)", "2"},
      {"v0", "vector", "0", "/s", "start velocity", ""},
      {"vf", "vector", "0", "/s", "end velocity", ""}};
  if (quintic) {
    d.push_back({"a0", "vector", "0", "/s^2", "start acceleration", ""});
    d.push_back({"af", "vector", "0", "/s^2", "end acceleration", ""});
  }
  d.push_back({"t0", "double", "0", "s", "start time of the move", ""});
  d.push_back({"ports", "string", "none", "-",
               std::string("boundary values read from inputs of the same name instead of "
                           "parameters, e.g. \"q0 qf\" (any of q0 qf v0 vf ") +
                   (quintic ? "a0 af " : "") + "tf)",
               ""});
  return d;
}

const std::vector<PortDoc> kTrajectoryPorts = {
    port("q0..tf", "in", "n / 1", "as params", "boundary values listed in `ports`"),
    port("q", "out", "n", "rad or m", "q(t)"), port("qd", "out", "n", "/s", "dq/dt"),
    port("qdd", "out", "n", "/s^2", "d2q/dt2")};

}  // namespace

void register_arm(engine::Registry& r) {
  r.add({.type = "MakeTransform",
         .category = "arm",
         .summary = "Homogeneous transform T = [R k; 0 0 0 1] from a rotation and a translation",
         .ports = {port("R", "in", "3x3", "-", "rotation (columns e_1 e_2 e_3, K-1)"),
                   port("k", "in", "3", "m", "origin of O_1 in O_0"),
                   port("T", "out", "4x4", "-, m", "T")},
         .params = {},
         .equation = "T = [R k; 0 0 0 1]; [p; 1] = T [p'; 1] (p = k + R p')",
         .reference = "SPEC 8.1 K-1, K-2, K-3 (EK-1, EK-2)",
         .notes = "Stateless; feeds through from R and k. R is not checked for orthonormality."},
        [](const std::string& id, Attributes&) -> Made {
          return std::make_unique<arm::MakeTransform>(id);
        });

  r.add({.type = "SplitTransform",
         .category = "arm",
         .summary = "Rotation R and translation k of a homogeneous transform",
         .ports = {port("T", "in", "4x4", "-, m", "T"), port("R", "out", "3x3", "-", "R"),
                   port("k", "out", "3", "m", "k")},
         .params = {},
         .equation = "T = [R k; 0 0 0 1]",
         .reference = "SPEC 8.1 K-3",
         .notes = "Stateless; feeds through from T."},
        [](const std::string& id, Attributes&) -> Made {
          return std::make_unique<arm::SplitTransform>(id);
        });

  r.add({.type = "ComposeTransform",
         .category = "arm",
         .summary = "Product of homogeneous transforms in1 in2 ... inN",
         .ports = {port("in1..inN", "in", "4x4", "-, m", "^{k}_{k+1}T in chain order"),
                   port("out", "out", "4x4", "-, m", "in1 in2 ... inN")},
         .params = {{"inputs", "int", "2", "-", "number of factors N >= 2", ""}},
         .equation = "out = in1 in2 ... inN  (^i_nT = prod_{k=i}^{n-1} ^k_{k+1}T)",
         .reference = "SPEC 8.1 K-6 (EK-3)",
         .notes = "Stateless; feeds through from every input."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<arm::ComposeTransform>(id, p.get<int>("inputs", 2));
        });

  r.add({.type = "InvertTransform",
         .category = "arm",
         .summary = "Inverse of a rigid transform by K-4 (not a general matrix inverse)",
         .ports = {port("in", "in", "4x4", "-, m", "T = [R k; 0 1]"),
                   port("out", "out", "4x4", "-, m", "T^-1")},
         .params = {},
         .equation = "T^-1 = [R^T, -R^T k; 0 0 0 1]",
         .reference = "SPEC 8.1 K-4",
         .notes = "Stateless; feeds through. Valid for rigid transforms only (R orthonormal)."},
        [](const std::string& id, Attributes&) -> Made {
          return std::make_unique<arm::InvertTransform>(id);
        });

  r.add({.type = "ApplyTransform",
         .category = "arm",
         .summary = "Transform an object matrix: [Object]_n = T [Object]_s",
         .ports = {port("T", "in", "4x4", "-, m", "T"),
                   port("in", "in", "4xN", "m", "object matrix, homogeneous columns [x y z 1]"),
                   port("out", "out", "4xN", "m", "T in")},
         .params = {},
         .equation = "out = T in",
         .reference = "SPEC 8.1 K-5",
         .notes = "Stateless; feeds through from T and in. N from the input."},
        [](const std::string& id, Attributes&) -> Made {
          return std::make_unique<arm::ApplyTransform>(id);
        });

  r.add({.type = "CuboidSource",
         .category = "arm",
         .summary = "The cuboid a x b x c of Doc B Fig 2.3 as a 4 x 8 object matrix",
         .ports = {port("out", "out", "4x8", "m", "columns P_0..P_7")},
         .params = {{"a", "double", "1", "m", "edge along x (> 0)", ""},
                    {"b", "double", "1", "m", "edge along y (> 0)", ""},
                    {"c", "double", "1", "m", "edge along z (> 0)", ""}},
         .equation = "x: 0 0 a a 0 0 a a; y: 0 b b 0 0 b b 0; z: 0 0 0 0 c c c c; 1 ... 1",
         .reference = "SPEC 8.1 K-5",
         .notes = "No inputs; constant sample time."},
        [](const std::string& id, Attributes& p) -> Made {
          const double a = p.get<double>("a", 1.0), b = p.get<double>("b", 1.0);
          return std::make_unique<arm::CuboidSource>(id, a, b, p.get<double>("c", 1.0));
        });

  r.add({.type = "RelativeTransform",
         .category = "arm",
         .summary = "Relative transform ^i_nT of a chain from its link transforms",
         .ports = {port("links", "in", "4x4m", "-, m",
                        "^k_{k+1}T, k = 0..m-1, side by side (DhChain links=\"true\")"),
                   port("out", "out", "4x4", "-, m", "^i_nT")},
         .params = {{"i", "int", "0", "-", "first frame i >= 0", ""},
                    {"n", "int", "", "-", "last frame n > i (n <= m)", "1"}},
         .equation = "^i_nT = prod_{k=i}^{n-1} ^k_{k+1}T; P^(i) = ^i_nT P^(n)",
         .reference = "SPEC 8.1 K-6 (EK-3, EK-5)",
         .notes = "Stateless; feeds through from links."},
        [](const std::string& id, Attributes& p) -> Made {
          const int i = p.get<int>("i", 0);
          return std::make_unique<arm::RelativeTransform>(id, i, p.require<int>("n"));
        });

  r.add({.type = "DhChain",
         .category = "arm",
         .summary = "Forward kinematics of a Denavit-Hartenberg chain: flange pose, link frames, "
                    "Jacobian",
         .ports = {port("q", "in", "n", "rad, m", "joint values (axis values A_i)"),
                   port("T", "out", "4x4", "-, m", "^0_nT flange pose"),
                   port("p", "out", "3", "m", "flange position"),
                   port("R", "out", "3x3", "-", "flange rotation"),
                   port("frames", "out", "4x4n", "-, m", "^0_iT, i = 1..n (frames=\"true\")"),
                   port("links", "out", "4x4n", "-, m", "^{i-1}_iT (links=\"true\")"),
                   port("J", "out", "6xn", "m, -",
                        "geometric Jacobian [dp/dq; omega per qdot] (jacobian=\"true\")")},
         .params = {kDh, kJoints, kAngles,
                    {"frames", "bool", "false", "-", "output every link frame", ""},
                    {"links", "bool", "false", "-", "output every link transform", ""},
                    {"jacobian", "bool", "false", "-", "output the geometric Jacobian", ""}},
         .equation = kDhEquation,
         .reference = "SPEC 8.2 K-7, K-8, K-9 corrected (EK-4, EK-5, EK-6 T(a) last entry 1, "
                      "EK-7 element (2,3) = -cos th sin al); table SPEC 8.6",
         .notes = "Stateless; feeds through from q. theta_i = direction q_i + theta_off_i "
                  "(revolute), d_i = direction q_i + d_i (prismatic). At most 12 joints."},
        make_chain);

  r.add({.type = "CartesianPointStorage",
         .category = "arm",
         .summary = "Taught start/end joint configurations -> start/end TCP poses through FK "
                    "(Fig 2.14)",
         .ports = {port("p_start", "out", "3", "m", "start TCP position"),
                   port("p_end", "out", "3", "m", "end TCP position"),
                   port("R_start", "out", "3x3", "-", "start TCP rotation"),
                   port("R_end", "out", "3x3", "-", "end TCP rotation"),
                   port("q_start", "out", "n", "rad, m", "taught start configuration"),
                   port("q_end", "out", "n", "rad, m", "taught end configuration")},
         .params = {kDh, kJoints, kAngles,
                    {"q_start", "vector", "", "angles, m", "taught start configuration",
                     "[0 -1]"},
                    {"q_end", "vector", "", "angles, m", "taught end configuration", "[0.5 -1]"}},
         .equation = std::string("[R p; 0 1] = ^0_nT(q_start), ^0_nT(q_end); ") + kDhEquation,
         .reference = "Fig 2.14; SPEC 4.14, 8.5; K-8, K-9",
         .notes = "No inputs; constant sample time (the teach pendant's configurations are "
                  "parameters)."},
        make_storage);

  r.add({.type = "InverseKinematics",
         .category = "arm",
         .summary = "Inverse kinematics of a DH chain: damped least squares on position and "
                    "orientation, warm-started, discrete",
         .ports = {port("p", "in", "3", "m", "target flange position"),
                   port("R", "in", "3x3", "-", "target flange rotation"),
                   port("q", "out", "n", "rad, m", "joint solution (within the limits)"),
                   port("status", "out", "3", "-",
                        "[converged 1/0, iterations, residual max(|e_p| m, |e_o| rad)]")},
         .params = {kDh, kJoints, kAngles,
                    {"q0", "vector", "", "angles, m", "initial guess (warm start of sample 0)",
                     "[0 -1]"},
                    {"period", "double", "0.001", "s", "sample period", ""},
                    {"damping", "double", "0.001", "m", "lambda of the damped least squares", ""},
                    {"max_iterations", "int", "100", "-", "iterations before giving up", ""},
                    {"tol_position", "double", "1e-11", "m", "position tolerance", ""},
                    {"tol_orientation", "double", "1e-11", "rad", "orientation tolerance", ""},
                    {"max_step", "double", "0.2", "rad, m", "largest joint step per iteration",
                     ""}},
         .equation = "e = [p_t - p(q); log(R_t R(q)^T)], dq = J^T (J J^T + lambda^2 I)^-1 e, "
                     "q <- clamp(q + dq, lower, upper) with backtracking, until |e_p| <= "
                     "tol_position and |e_o| <= tol_orientation",
         .reference = "Fig 2.14 (inverse kinematics); SPEC 4.14, 8.5, P-10; FK by K-8, K-9",
         .notes = "Discrete (period); discrete state 'q' = the previous sample's solution (warm "
                  "start). Feeds through from p and R at its hits. Not converged within "
                  "max_iterations (unreachable or beyond the limits): run-time error naming the "
                  "block and the time."},
        make_ik);

  r.add({.type = "EulerToRotation",
         .category = "arm",
         .summary = "Rotation matrix of Euler angles: roll-yaw-roll, roll-pitch-yaw or "
                    "roll-pitch-roll",
         .ports = {port("angles", "in", "3", "rad", "(alpha beta gamma) | (phi theta phit) | "
                                                    "(vt lam sig)"),
                   port("R", "out", "3x3", "-", "rotation")},
         .params = {{"convention", "string", "", "-",
                     "ryr: Rz Rx' Rz'' | rpy: Rz Ry' Rx'' | rpr: Rz Ry' Rz''", "rpy"}},
         .equation = "R = R_z(a1) R_x(a2) R_z(a3) | R_z(a1) R_y(a2) R_x(a3) | R_z(a1) R_y(a2) "
                     "R_z(a3)",
         .reference = "SPEC 8.3 K-10, K-11, K-12 (EK-8, EK-10, EK-11)",
         .notes = "Stateless; feeds through."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<arm::EulerToRotation>(
              id, arm::euler_convention(p.require<std::string>("convention")));
        });

  r.add({.type = "RotationToEuler",
         .category = "arm",
         .summary = "Euler angles of a rotation matrix, with the alternative triple and a "
                    "singular-case flag",
         .ports = {port("R", "in", "3x3", "-", "rotation"),
                   port("angles", "out", "3", "rad",
                        "ryr: beta in [0, pi]; rpy: theta in [-pi/2, pi/2]; rpr: lam in [0, pi]; "
                        "outer angles in (-pi, pi]"),
                   port("alt", "out", "3", "rad",
                        "alternative triple of the same matrix: ryr/rpr (a1+pi, -a2, a3+pi), "
                        "rpy (a1+pi, pi-a2, a3+pi)"),
                   port("singular", "out", "1", "-",
                        "+1 only a1+a3 determined, -1 only the difference, 0 regular (then a3 = 0 "
                        "and a1 carries it)")},
         .params = {{"convention", "string", "", "-", "ryr | rpy | rpr", "ryr"},
                    {"singular_tol", "double", "1e-9", "-",
                     "singular when sin (ryr, rpr) or cos (rpy) of the middle angle <= this", ""}},
         .equation = "ryr: b = atan2(sqrt(r31^2+r32^2), r33), a = atan2(r13, -r23), g = atan2(r31, "
                     "r32); rpy: th = atan2(-r31, sqrt(r11^2+r21^2)), phi = atan2(r21, r11), phit "
                     "= atan2(r32, r33); rpr: lam = atan2(sqrt(r13^2+r23^2), r33), vt = atan2(r23, "
                     "r13), sig = atan2(r32, -r31); singular: see SPEC 8.3",
         .reference = "SPEC 8.3 K-10, K-11, K-12 extraction; EK-9, EK-11..EK-14",
         .notes = "Stateless; feeds through."},
        [](const std::string& id, Attributes& p) -> Made {
          const auto c = arm::euler_convention(p.require<std::string>("convention"));
          return std::make_unique<arm::RotationToEuler>(id, c, p.get<double>("singular_tol", 1e-9));
        });

  r.add({.type = "CubicTrajectory",
         .category = "arm",
         .summary = "Cubic point-to-point trajectory per coordinate (vector), holds the end value",
         .ports = kTrajectoryPorts,
         .params = trajectory_params(false),
         .equation = "q = a0 + a1 tau + a2 tau^2 + a3 tau^3, tau = t - t0 in [0, tf]; a0 = q0, "
                     "a1 = v0, a2 = 3(qf-q0)/tf^2 - (2v0+vf)/tf, a3 = -2(qf-q0)/tf^3 + "
                     "(v0+vf)/tf^2 (v0 = vf = 0: K-13)",
         .reference = "SPEC 8.4 K-13 (EK-16); Fig 2.14 planner (SPEC 4.14, EK-18)",
         .notes = "Stateless; feeds through from the boundary inputs. Before t0: q0; after t0 + "
                  "tf: q(tf) = qf; qd = qdd = 0 outside the move."},
        [](const std::string& id, Attributes& p) {
          return make_trajectory(id, p, arm::PolyTrajectory::Kind::kCubic);
        });

  r.add({.type = "QuinticTrajectory",
         .category = "arm",
         .summary = "Quintic point-to-point trajectory per coordinate (vector), holds the end "
                    "value",
         .ports = kTrajectoryPorts,
         .params = trajectory_params(true),
         .equation = "q = sum_{k=0}^{5} a_k tau^k, tau = t - t0 in [0, tf]; a0 = q0, a1 = v0, a2 = "
                     "a0/2, a3..a5 of K-14 (= the K-15 linear solve)",
         .reference = "SPEC 8.4 K-14, K-15 (EK-15)",
         .notes = "Stateless; feeds through from the boundary inputs. Before t0: q0; after t0 + "
                  "tf: q(tf) = qf; qd = qdd = 0 outside the move."},
        [](const std::string& id, Attributes& p) {
          return make_trajectory(id, p, arm::PolyTrajectory::Kind::kQuintic);
        });

  r.add({.type = "JointMotor",
         .category = "arm",
         .summary = "Joint drive per axis: rate command limited to the axis speed, first- or "
                    "second-order",
         .ports = {port("u", "in", "n", "rad/s", "joint rate command (e.g. a Pid output)"),
                   port("q", "out", "n", "rad, m", "joint position"),
                   port("qd", "out", "n", "rad/s", "joint rate, |qd| <= v_max")},
         .params = {{"order", "int", "1", "-",
                     "1: q' = sat(K u); 2: tau w' = sat(K u) - w, q' = w", ""},
                    {"gain", "double", "1", "-", "K", ""},
                    {"tau", "double", "0.01", "s", "speed-loop time constant (order 2)", ""},
                    {"v_max", "vector", "inf", "rad/s",
                     "axis speed limits in `angles`/s (SPEC 8.6: 100 100 100 154 167 251 deg/s)", ""},
                    {"q0", "vector", "0", "angles", "initial joint positions", ""},
                    {"angles", "string", "rad", "-",
                     "unit of q0 and v_max: rad | deg (signals are always rad, rad/s)", ""}},
         .equation = "order 1: q' = sat(K u, -v_max, v_max); order 2: tau w' = sat(K u, -v_max, "
                     "v_max) - w, q' = w",
         .reference = "Fig 2.14 motor driver / motor dynamics (SPEC 4.14, 8.5); speed limits "
                      "SPEC 8.6 (provisional)",
         .notes = "States 'q' (and 'w' for order 2). q has no feedthrough; qd feeds through from "
                  "u for order 1 only. Doc B gives no drive data: gain and tau are parameters."},
        [](const std::string& id, Attributes& p) -> Made {
          arm::JointMotor::Params q;
          const double unit = angle_unit(p);
          q.order = p.get<int>("order", 1);
          q.gain = p.get<double>("gain", 1.0);
          q.tau = p.get<double>("tau", 0.01);
          q.v_max = p.get<Eigen::VectorXd>("v_max", q.v_max) * unit;
          q.q0 = p.get<Eigen::VectorXd>("q0", q.q0) * unit;
          return std::make_unique<arm::JointMotor>(id, std::move(q));
        });

  r.add({.type = "PositionErrorCheck",
         .category = "arm",
         .summary = "Position-error check of Fig 2.14: actual vs planned TCP position",
         .ports = {port("p_ref", "in", "3", "m", "planned (computed) position"),
                   port("p", "in", "3", "m", "actual position"),
                   port("e", "out", "3", "m", "p_ref - p"), port("err", "out", "1", "m", "|e|"),
                   port("match", "out", "1", "-", "1 while |e| <= tol, else 0")},
         .params = {{"tol", "double", "1e-4", "m", "match tolerance (> 0)", ""}},
         .equation = "e = p_ref - p, err = |e|, match = (err <= tol)",
         .reference = "Fig 2.14 position-error check (SPEC 4.14, 8.5)",
         .notes = "Stateless; feeds through from both inputs."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<arm::PositionErrorCheck>(id, p.get<double>("tol", 1e-4));
        });
}

}  // namespace blocks

// Registry entries (documentation + XML factory) of the prototype hardware blocks of chapter 7:
// the proposed plant (Appendix B, P-7), the steering motor (Fig 7.5 plant side) and the
// sensors (Fig 7.2, Fig 7.3). SPEC 4.10-4.13, Appendix B, ER-30.

#include <memory>
#include <numbers>
#include <string>

#include "blocks/cobot/plant.h"
#include "blocks/cobot/sensors.h"
#include "blocks/cobot/steering_motor.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

using engine::Attributes;
using Made = std::unique_ptr<engine::Block>;

Eigen::VectorXd default_alpha() {
  Eigen::VectorXd a(3);
  a << -std::numbers::pi / 6, std::numbers::pi / 2, 7 * std::numbers::pi / 6;  // SPEC 5.1
  return a;
}

const engine::ParamDoc kCountsPerRev{"counts_per_rev",
                                     "double",
                                     "",
                                     "count",
                                     "encoder counts per revolution N, an integer >= 1 (not "
                                     "given in the thesis, ER-30)",
                                     "1000"};

Made make_motor(const std::string& id, Attributes& p) {
  SteeringMotor::Params q;
  q.tau = p.get<double>("tau", 0.02);
  q.gain = p.get<double>("gain", 1.0);
  if (p.has("phi0") && p.raw("phi0") == "port")
    q.phi0_port = true;
  else
    q.phi0 = p.get<Eigen::VectorXd>("phi0", Eigen::VectorXd::Zero(1));
  q.omega0 = p.get<Eigen::VectorXd>("omega0", Eigen::VectorXd::Zero(1));
  return std::make_unique<SteeringMotor>(id, std::move(q));
}

}  // namespace

void register_cobot_hardware(engine::Registry& r) {
  r.add({.type = "CobotPlant",
         .category = "cobot",
         .summary = "Proposed kinematic plant of the pushed cobot (non-slipping steered wheels, "
                    "common size l)",
         .ports = {{"U_push", "in", "1", "m/s", "signed push speed"},
                   {"phi_c", "in", "3", "rad", "body-frame steering angles phi_i^C"},
                   {"T_ref", "in", "3", "-", "reference tangent T(s_hat): sign of w, speed scale"},
                   {"R", "out", "3", "m", "[X, Y, l_u theta] (state)"},
                   {"l", "out", "1", "m", "resize distance l (state)"},
                   {"R_dot", "out", "3", "m/s", "dR/dt"},
                   {"l_dot", "out", "1", "m/s", "dl/dt"},
                   {"phi", "out", "3", "rad", "world steering angles theta + phi_i^C"},
                   {"theta_dot", "out", "1", "rad/s", "dtheta/dt"}},
         .params = {{"q0", "vector", "", "m, m, rad, m", "initial [X0 Y0 theta0 l0]",
                     "[0.4536 0.0113 0.0339 0.226]"},
                    {"alpha", "vector", "[-pi/6 pi/2 7*pi/6]", "rad", "module angles alpha_i", ""},
                    {"l_u", "double", "1", "m/rad", "unit constant l_u", ""}},
         .equation = "A(q, phi) qdot = 0 with row i [-sin phi_i, cos phi_i, (l/l_u) cos(phi_i - "
                     "psi_i), sin(psi_i - phi_i)]; w = unit null vector (signed 3x3 minors), "
                     "T_ref.w_{1:3} > 0; qdot = (U_push / T_ref.w_{1:3}) w",
         .reference = "SPEC Appendix B (P-7), B-1; eqs. (5.1), (5.2) / S-37, S-38; S-70",
         .notes = "State q = [X, Y, l_u theta, l] (4). R, l: no feedthrough; phi from phi_c; "
                  "R_dot, l_dot, theta_dot from all inputs. l is free (mechanism range not "
                  "enforced). Throws (run stops, block named) when rank A < 3 or the motion "
                  "is orthogonal to T_ref."},
        [](const std::string& id, Attributes& p) -> Made {
          const Eigen::VectorXd q0 = p.require<Eigen::VectorXd>("q0");
          const Eigen::VectorXd alpha = p.get<Eigen::VectorXd>("alpha", default_alpha());
          return std::make_unique<CobotPlant>(id, q0, alpha, p.get<double>("l_u", 1.0));
        });

  r.add({.type = "SteeringMotor",
         .category = "cobot",
         .summary = "First-order steering drive per wheel: tau omega' = K cmd - omega, "
                    "phi_c' = omega",
         .ports = {{"cmd", "in", "n (inherited)", "-", "motor command (after the limiter)"},
                   {"phi0", "in", "n", "rad", "initial angles, read at t0 (phi0=\"port\")"},
                   {"phi_c", "out", "n", "rad", "body-frame steering angles (state)"},
                   {"omega", "out", "n", "rad/s", "steering rates (state)"}},
         .params = {{"tau", "double", "0.02", "s",
                     "motor time constant > 0 (not given in the thesis, ER-30)", ""},
                    {"gain", "double", "1", "rad/s", "rate per unit command K", ""},
                    {"phi0", "vector", "0", "rad",
                     "initial angles (scalar broadcast), or \"port\": from input 'phi0' at t0", ""},
                    {"omega0", "vector", "0", "rad/s", "initial rates", ""}},
         .equation = "tau domega/dt = K cmd - omega, dphi_c/dt = omega",
         .reference = "Fig 7.5 (plant side, SPEC 4.13); optional replacement of the ideal "
                      "steering of Appendix B (P-7); motor data ER-30",
         .notes = "States 'phi_c', 'omega'. No feedthrough. phi0=\"port\": memory 'ic_loaded', "
                  "states set at the first major step."},
        make_motor);

  r.add({.type = "Encoder",
         .category = "cobot",
         .summary = "Sampled incremental encoder: counts = floor(ratio angle N / 2 pi)",
         .ports = {{"angle", "in", "inherited", "rad", "joint angle driving the encoder"},
                   {"counts", "out", "as in", "count", "integer-valued counts (held)"}},
         .params = {kCountsPerRev,
                    {"ratio", "double", "1", "-",
                     "encoder turns per joint turn (10 for 1:10; negative: reversed)", ""},
                    {"period", "double", "", "s", "sample period of the I/O board (P-6: 0.001)",
                     "0.001"},
                    {"offset", "double", "0", "s", "first hit, 0 <= offset < period", ""}},
         .equation = "counts[k] = floor(ratio angle(t_k) N / (2 pi))",
         .reference = "Fig 7.2 Encoder (SPEC 4.10); N, ratios ER-30",
         .notes = "Discrete (sampled at the hits, held between). Stateless; feeds through at "
                  "the hits. Values within 1e-12 (relative) below a boundary count as reached."},
        [](const std::string& id, Attributes& p) -> Made {
          const double n = p.require<double>("counts_per_rev");
          const double ratio = p.get<double>("ratio", 1.0);
          const double period = p.require<double>("period");
          return std::make_unique<Encoder>(id, n, period, p.get<double>("offset", 0.0), ratio);
        });

  r.add({.type = "EncoderToAngle",
         .category = "cobot",
         .summary = "Encoder counts to calibrated joint angle",
         .ports = {{"counts", "in", "inherited", "count", "encoder counts"},
                   {"angle", "out", "as in", "rad", "joint angle"}},
         .params = {kCountsPerRev,
                    {"ratio", "double", "1", "-", "encoder turns per joint turn (10 for 1:10)", ""},
                    {"offset", "double", "0", "rad",
                     "joint angle at zero counts (initial angle, ER-30)", ""}},
         .equation = "angle = 2 pi counts / (N ratio) + offset",
         .reference = "Fig 7.2 ToRad, Ratio, Offset (SPEC 4.10); ER-30",
         .notes = "Stateless; angle feeds through from counts."},
        [](const std::string& id, Attributes& p) -> Made {
          const double n = p.require<double>("counts_per_rev");
          const double ratio = p.get<double>("ratio", 1.0);
          return std::make_unique<EncoderToAngle>(id, n, ratio, p.get<double>("offset", 0.0));
        });

  r.add({.type = "ArmKinematics",
         .category = "cobot",
         .summary = "Measuring-arm joint angles and rates to robot pose and pose rate",
         .ports = {{"q", "in", "3", "rad", "joint angles theta_1..theta_3"},
                   {"q_dot", "in", "3", "rad/s", "joint rates"},
                   {"R", "out", "3", "m", "R_c = [X, Y, l_u theta]"},
                   {"R_dot", "out", "3", "m/s", "dR_c/dt"}},
         .params = {{"d1", "double", "", "m", "link 1 length (not given, ER-30)", "0.3"},
                    {"d2", "double", "", "m", "link 2 length (not given, ER-30)", "0.3"},
                    {"l_u", "double", "1", "m/rad", "unit constant l_u", ""}},
         .equation = "X = d1 cos th1 + d2 cos(th1 + th2), Y = d1 sin th1 + d2 sin(th1 + th2), "
                     "theta = th1 + th2 + th3; rates by differentiation",
         .reference = "Fig 7.3; eqs. (3.6)-(3.8) / S-9..S-11, S-12",
         .notes = "Stateless; R from q, R_dot from q and q_dot. Arm base at the workspace origin."},
        [](const std::string& id, Attributes& p) -> Made {
          const double d1 = p.require<double>("d1");
          const double d2 = p.require<double>("d2");
          return std::make_unique<ArmKinematics>(id, d1, d2, p.get<double>("l_u", 1.0));
        });
}

}  // namespace blocks

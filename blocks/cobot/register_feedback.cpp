// Registry entries of the feedback blocks of chapter 6 (Doc A: eqs. (6.1), (6.2), (6.5);
// SPEC 2.12, 4.8, 4.9).

#include <memory>
#include <string>

#include "blocks/cobot/arc_length_estimator.h"
#include "blocks/cobot/feedback.h"
#include "blocks/cobot/workspace_reference.h"
#include "blocks/register_all.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

using engine::Attributes;
using engine::ParamDoc;
using Made = std::unique_ptr<engine::Block>;

Eigen::Vector3d gain3(Attributes& p, const std::string& name) {
  const Eigen::VectorXd g = p.require<Eigen::VectorXd>(name);
  if (g.size() == 1)
    return Eigen::Vector3d::Constant(g[0]);
  if (g.size() != 3)
    throw engine::ParameterError(name, "attribute '" + name +
                                           "': expected a scalar or 3 gains (X, Y, l_u theta), "
                                           "got " +
                                           std::to_string(g.size()) + " values");
  return g;
}

Made make_estimator(const std::string& id, Attributes& p) {
  ArcLengthEstimator::Params e;
  e.period = p.get<double>("period", e.period);
  e.offset = p.get<double>("offset", e.offset);
  e.s0 = p.get<double>("s0", e.s0);
  e.init_iterations = p.get<int>("init_iterations", e.init_iterations);
  return std::make_unique<ArcLengthEstimator>(id, e, read_path_params(p), &p.scope());
}

Made make_workspace_feedback(const std::string& id, Attributes& p) {
  const Eigen::Vector3d G1 = gain3(p, "G1"), G2 = gain3(p, "G2");
  const double L = p.get<double>("L", 1.0);
  const std::string sign = p.get<std::string>("tangent_sign", "none");
  if (sign != "none" && sign != "U")
    throw engine::ParameterError("tangent_sign",
                                 "attribute 'tangent_sign': expected 'none' or "
                                 "'U', got '" +
                                     sign + "'");
  return std::make_unique<WorkspaceFeedback>(id, G1, G2, L, sign == "U");
}

Made make_resize_feedback(const std::string& id, Attributes& p) {
  const double G3 = p.require<double>("G3");
  const double L = p.get<double>("L", 1.0);
  const bool damping = p.has("G4");
  const double G4 = p.get<double>("G4", 0.0);
  return std::make_unique<ResizeFeedback>(id, G3, L, damping, G4);
}

}  // namespace

void register_cobot_feedback(engine::Registry& r) {
  std::vector<ParamDoc> est_params = {
      {"period", "double", "0.001", "s", "sample time of the estimator", ""},
      {"offset", "double", "0", "s", "sample-time offset", ""},
      {"s0", "double", "0", "m", "estimate before the first sample (SPEC [I]: start of path)", ""},
      {"init_iterations", "int", "0", "-",
       "extra (6.1) iterations at the first sample (Appendix B: start at the fixed point at rest)",
       ""}};
  for (const ParamDoc& d : path_param_docs()) est_params.push_back(d);
  r.add({.type = "ArcLengthEstimator",
         .category = "cobot",
         .summary = "Arc length of the reference point nearest the measured pose (discrete)",
         .ports = {{"R_c", "in", "3", "m", "measured pose [X, Y, l_u theta]"},
                   {"s_hat", "out", "1", "m", "estimated arc length"},
                   {"R_ref", "out", "3", "m", "R_r(s_hat)"},
                   {"T_ref", "out", "3", "-", "T_r(s_hat)"},
                   {"kN_ref", "out", "3", "1/m", "kappaN_r(s_hat)"}},
         .params = est_params,
         .equation = "s^(1) = s^(0) + (R_c^(1) - R_r(s^(0))) . T_r(s^(0)), once per sample; "
                     "outputs the reference at s^(1)",
         .reference = "Fig 6.1, 6.2; eq. (6.1) / S-61; SPEC 2.12, 4.8, A.6",
         .notes = "Discrete (period, offset): state [s^(0), primed]; outputs feed through from "
                  "R_c at hits and are held between them. The reference path is the block's own "
                  "(attributes of WorkspaceReference). At rest the estimate stays at the foot "
                  "point; on a line it reaches it in one step."},
        make_estimator);

  r.add({.type = "WorkspaceFeedback",
         .category = "cobot",
         .summary = "Curvature compensation dkN = G1/L^2 dR + G2/L dT (workspace feedback)",
         .ports = {{"R_ref", "in", "3", "m", "reference pose R_r(s_hat)"},
                   {"T_ref", "in", "3", "-", "reference tangent"},
                   {"R_c", "in", "3", "m", "measured pose"},
                   {"T_c", "in", "3", "-", "measured tangent"},
                   {"U", "in", "1", "m/s", "speed along the path (read only with tangent_sign=\"U\")"},
                   {"dkN", "out", "3", "1/m", "delta kappaN added to the reference kappaN"}},
         .params = {{"G1", "vector", "", "-",
                     "position gains on (X, Y, l_u theta) (a scalar is "
                     "broadcast); dissertation: 50",
                     "[50 50 50]"},
                    {"G2", "vector", "", "-", "tangent gains; dissertation: 20", "[20 20 20]"},
                    {"L", "double", "1", "m", "unit constant (value not given: SPEC P-9)", ""},
                    {"tangent_sign", "string", "none", "-",
                     "none | U: multiply the tangent term by sign(U) (SPEC C.6)", ""}},
         .equation = "dkN = (G1/L^2)(R_ref - R_c) + sigma (G2/L)(T_ref - T_c), sigma = 1 or "
                     "sign(U)",
         .reference = "eq. (6.2) / S-62; (6.3), (6.4) / S-63, S-64; SPEC 2.12, C.6",
         .notes = "Errors are reference minus actual. Stateless; feeds through."},
        make_workspace_feedback);

  r.add({.type = "ResizeFeedback",
         .category = "cobot",
         .summary = "Resize compensation dE'' = G3/L^2 dE (+ optional damping G4/L dE')",
         .ports = {{"E_ref", "in", "2", "m, rad", "E_i reference"},
                   {"E_c", "in", "2", "m, rad", "E_i measured"},
                   {"dE_ref", "in", "2", "-, rad/m", "E_i' reference (only with G4)"},
                   {"dE_c", "in", "2", "-, rad/m", "E_i' measured (only with G4)"},
                   {"ddE_fb", "out", "2", "1/m, rad/m^2", "delta(E_i'') added to E_i''"}},
         .params = {{"G3", "double", "", "-",
                     "resize gain per wheel; +10 (the helix's printed -10 diverges: ER-16)", "10"},
                    {"L", "double", "1", "m", "unit constant (SPEC P-9)", ""},
                    {"G4", "double", "(absent: printed law)", "-",
                     "damping gain on dE' (not in the dissertation); giving it adds the inputs "
                     "dE_ref and dE_c",
                     ""}},
         .equation = "ddE_fb = (G3/L^2)(E_ref - E_c) [+ (G4/L)(dE_ref - dE_c)]",
         .reference = "eq. (6.5) / S-65; SPEC 2.12, A.5 (undamped without G4)",
         .notes = "Stateless; feeds through. With (6.5) alone the size error obeys e'' = -G3 e "
                  "in s (undamped, quarter period 0.497 m for G3 = 10)."},
        make_resize_feedback);

  r.add(
      {.type = "MeasuredMotion",
       .category = "cobot",
       .summary = "Measured tangent T_c = R_dot/|R_dot| and speed U = T_ref . R_dot",
       .ports = {{"R_dot", "in", "3", "m/s", "measured pose rate"},
                 {"T_ref", "in", "3", "-", "reference tangent at s_hat"},
                 {"T_c", "out", "3", "-", "measured tangent (T_ref at rest)"},
                 {"U", "out", "1", "m/s", "speed along the reference path"}},
       .params = {{"min_speed", "double", "1e-9", "m/s", "below this |R_dot| counts as rest", ""}},
       .equation = "T_c = R_dot/|R_dot|, U = T_ref . R_dot",
       .reference = "Fig 6.5 RobotFeedback; SPEC 4.9, Appendix B (sensing)",
       .notes = "Stateless; feeds through. At rest T_c = T_ref, so the tangent error vanishes."},
      [](const std::string& id, Attributes& p) -> Made {
        return std::make_unique<MeasuredMotion>(id, p.get<double>("min_speed", 1e-9));
      });

  r.add({.type = "MeasuredResize",
         .category = "cobot",
         .summary = "Measured resize coordinates E_c = [l_c, alpha], dE_c = [l_dot/U, 0]",
         .ports = {{"l_c", "in", "1", "m", "measured size"},
                   {"l_dot", "in", "1", "m/s", "its time rate"},
                   {"U", "in", "1", "m/s", "speed along the reference path"},
                   {"E_c", "out", "2", "m, rad", "[l_c, alpha]"},
                   {"dE_c", "out", "2", "-, rad/m", "[dl/ds, 0] (0 while |U| < min_speed)"}},
         .params = {{"alpha", "double", "", "rad", "module angle of the wheel", "-pi/6"},
                    {"min_speed", "double", "1e-9", "m/s", "below this |U| the rate is 0", ""}},
         .equation = "E_c = [l_c, alpha], dE_c = [l_dot / U, 0]",
         .reference = "Fig 6.5 SizeFeedback; Fig 7.4; SPEC 4.9, 4.12",
         .notes = "Stateless; E_c feeds through from l_c, dE_c from l_dot and U."},
        [](const std::string& id, Attributes& p) -> Made {
          const double alpha = p.require<double>("alpha");
          return std::make_unique<MeasuredResize>(id, alpha, p.get<double>("min_speed", 1e-9));
        });
}

}  // namespace blocks

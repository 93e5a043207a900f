#include "blocks/cobot/feedback.h"

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

// A gain attribute of WorkspaceFeedback: a scalar (broadcast) or 3 gains.
Eigen::Vector3d workspace_feedback_gain3(engine::Attributes& p, const std::string& name) {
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

void positive(const char* name, double v, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw engine::ParameterError(name, std::string("attribute '") + name + "': expected > 0 " +
                                           unit + ", got " + checks::num(v));
}

}  // namespace

const engine::BlockRegistration kWorkspaceFeedbackRegistration{
    {.type = "WorkspaceFeedback",
     .category = "cobot",
     .summary = "Curvature compensation dkN = G1/L^2 dR + G2/L dT (workspace feedback)",
     .params = {{"G1", "vector", "", "-",
                 "position gains on (X, Y, l_u theta) (a scalar is "
                 "broadcast); dissertation: 50",
                 "[50 50 50]", "finite"},
                {"G2", "vector", "", "-", "tangent gains; dissertation: 20", "[20 20 20]",
                 "finite"},
                {"L", "double", "1", "m", "unit constant (value not given: SPEC P-9)", "", "> 0"},
                {"tangent_sign", "string", "none", "-",
                 "none | U: multiply the tangent term by sign(U) (SPEC C.6)", "", "none | U"}},
     .equation = "dkN = (G1/L^2)(R_ref - R_c) + sigma (G2/L)(T_ref - T_c), sigma = 1 or "
                 "sign(U)",
     .reference = "eq. (6.2) / S-62; (6.3), (6.4) / S-63, S-64; SPEC 2.12, C.6",
     .notes = "Errors are reference minus actual. Stateless; feeds through."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const Eigen::Vector3d G1 = workspace_feedback_gain3(p, "G1");
      const Eigen::Vector3d G2 = workspace_feedback_gain3(p, "G2");
      const double L = p.get<double>("L");
      const std::string sign = p.get<std::string>("tangent_sign");
      if (sign != "none" && sign != "U")
        throw engine::ParameterError("tangent_sign",
                                     "attribute 'tangent_sign': expected 'none' or "
                                     "'U', got '" +
                                         sign + "'");
      return std::make_unique<WorkspaceFeedback>(id, G1, G2, L, sign == "U");
    }};

const engine::BlockRegistration kResizeFeedbackRegistration{
    {.type = "ResizeFeedback",
     .category = "cobot",
     .summary = "Resize compensation dE'' = G3/L^2 dE (+ optional damping G4/L dE')",
     // The example instance has no G4, so these two optional inputs are documented here.
     .ports = {{"dE_ref", "in", "2", "-, rad/m", "E_i' reference (only with G4)"},
               {"dE_c", "in", "2", "-, rad/m", "E_i' measured (only with G4)"}},
     .params = {{"G3", "double", "", "-",
                 "resize gain per wheel; +10 (the helix's printed -10 diverges: ER-16)", "10",
                 "finite"},
                {"L", "double", "1", "m", "unit constant (SPEC P-9)", "", "> 0"},
                {"G4", "double", "(absent: printed law)", "-",
                 "damping gain on dE' (not in the dissertation); giving it adds the inputs "
                 "dE_ref and dE_c",
                 "", "finite"}},
     .equation = "ddE_fb = (G3/L^2)(E_ref - E_c) [+ (G4/L)(dE_ref - dE_c)]",
     .reference = "eq. (6.5) / S-65; SPEC 2.12, A.5 (undamped without G4)",
     .notes = "Stateless; feeds through. With (6.5) alone the size error obeys e'' = -G3 e "
              "in s (undamped, quarter period 0.497 m for G3 = 10)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double G3 = p.require<double>("G3");
      const double L = p.get<double>("L");
      const bool damping = p.has("G4");  // absent: the printed law (6.5), no damping inputs
      // Unused without damping; read with a fallback (its default "(absent: ...)" is no value)
      // so that, absent, G4 is still among the known attributes an unknown one's message lists.
      const double G4 = p.get<double>("G4", 0.0);
      return std::make_unique<ResizeFeedback>(id, G3, L, damping, G4);
    }};

const engine::BlockRegistration kMeasuredMotionRegistration{
    {.type = "MeasuredMotion",
     .category = "cobot",
     .summary = "Measured tangent T_c = R_dot/|R_dot| and speed U = T_ref . R_dot",
     .params = {{"min_speed", "double", "1e-9", "m/s", "below this |R_dot| counts as rest", "",
                 "> 0"}},
     .equation = "T_c = R_dot/|R_dot|, U = T_ref . R_dot",
     .reference = "Fig 6.5 RobotFeedback; SPEC 4.9, Appendix B (sensing)",
     .notes = "Stateless; feeds through. At rest T_c = T_ref, so the tangent error vanishes."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<MeasuredMotion>(id, p.get<double>("min_speed"));
    }};

const engine::BlockRegistration kMeasuredResizeRegistration{
    {.type = "MeasuredResize",
     .category = "cobot",
     .summary = "Measured resize coordinates E_c = [l_c, alpha], dE_c = [l_dot/U, 0]",
     .params = {{"alpha", "double", "", "rad", "module angle of the wheel", "-pi/6", "finite"},
                {"min_speed", "double", "1e-9", "m/s", "below this |U| the rate is 0", "",
                 "> 0"}},
     .equation = "E_c = [l_c, alpha], dE_c = [l_dot / U, 0]",
     .reference = "Fig 6.5 SizeFeedback; Fig 7.4; SPEC 4.9, 4.12",
     .notes = "Stateless; E_c feeds through from l_c, dE_c from l_dot and U."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double alpha = p.require<double>("alpha");
      return std::make_unique<MeasuredResize>(id, alpha, p.get<double>("min_speed"));
    }};

WorkspaceFeedback::WorkspaceFeedback(std::string id, const Eigen::Vector3d& G1,
                                     const Eigen::Vector3d& G2, double L, bool tangent_sign)
    : Block(std::move(id), "WorkspaceFeedback"), G1_(G1), G2_(G2), L_(L), sign_(tangent_sign) {
  checks::finite("G1", Eigen::MatrixXd(G1));
  checks::finite("G2", Eigen::MatrixXd(G2));
  positive("L", L, "m");
  R_ref_ = declare_input("R_ref", engine::Shape::vector(3), "m", "reference pose R_r(s_hat)");
  T_ref_ = declare_input("T_ref", engine::Shape::vector(3), "-", "reference tangent");
  R_c_ = declare_input("R_c", engine::Shape::vector(3), "m", "measured pose");
  T_c_ = declare_input("T_c", engine::Shape::vector(3), "-", "measured tangent");
  U_ = declare_input("U", engine::Shape::scalar(), "m/s",
                     "speed along the path (read only with tangent_sign=\"U\")");
  declare_output("dkN", engine::Shape::vector(3), &WorkspaceFeedback::calc, engine::Feedthrough::all(), "1/m",
                 "delta kappaN added to the reference kappaN");
}

void WorkspaceFeedback::calc(const engine::Eval& ev, engine::VectorRef y) const {
  const Eigen::Vector3d dR = ev.input(R_ref_) - ev.input(R_c_);  // reference minus actual
  const Eigen::Vector3d dT = ev.input(T_ref_) - ev.input(T_c_);
  const double sigma = sign_ && ev.input(U_)[0] < 0.0 ? -1.0 : 1.0;  // SPEC C.6 option
  // delta kappaN, eq. (6.2) = S-62
  y = G1_.cwiseProduct(dR) / (L_ * L_) + sigma * G2_.cwiseProduct(dT) / L_;
}

ResizeFeedback::ResizeFeedback(std::string id, double G3, double L, bool damping, double G4)
    : Block(std::move(id), "ResizeFeedback"), G3_(G3), L_(L), G4_(G4), damping_(damping) {
  checks::finite("G3", G3);
  checks::finite("G4", G4);
  positive("L", L, "m");
  E_ref_ = declare_input("E_ref", engine::Shape::vector(2), "m, rad", "E_i reference");
  E_c_ = declare_input("E_c", engine::Shape::vector(2), "m, rad", "E_i measured");
  if (damping_) {
    dE_ref_ = declare_input("dE_ref", engine::Shape::vector(2), "-, rad/m",
                            "E_i' reference (only with G4)");
    dE_c_ = declare_input("dE_c", engine::Shape::vector(2), "-, rad/m",
                          "E_i' measured (only with G4)");
  }
  declare_output("ddE_fb", engine::Shape::vector(2), &ResizeFeedback::calc, engine::Feedthrough::all(), "1/m, rad/m^2",
                 "delta(E_i'') added to E_i''");
}

void ResizeFeedback::calc(const engine::Eval& ev, engine::VectorRef y) const {
  y = G3_ / (L_ * L_) * (ev.input(E_ref_) - ev.input(E_c_));  // eq. (6.5) = S-65
  if (damping_)
    y += G4_ / L_ * (ev.input(dE_ref_) - ev.input(dE_c_));  // damping (not in thesis)
}

MeasuredMotion::MeasuredMotion(std::string id, double min_speed)
    : Block(std::move(id), "MeasuredMotion"), min_speed_(min_speed) {
  positive("min_speed", min_speed, "m/s");
  R_dot_ = declare_input("R_dot", engine::Shape::vector(3), "m/s", "measured pose rate");
  T_ref_ = declare_input("T_ref", engine::Shape::vector(3), "-", "reference tangent at s_hat");
  declare_output("T_c", engine::Shape::vector(3), &MeasuredMotion::calc_T, engine::Feedthrough::all(), "-",
                 "measured tangent (T_ref at rest)");
  declare_output("U", engine::Shape::scalar(), &MeasuredMotion::calc_U, engine::Feedthrough::all(), "m/s",
                 "speed along the reference path");
}

void MeasuredMotion::calc_T(const engine::Eval& ev, engine::VectorRef y) const {
  const Eigen::Vector3d v = ev.input(R_dot_);
  const double speed = v.norm();
  if (speed < min_speed_)
    y = ev.input(T_ref_);  // at rest: no tangent error
  else
    y = v / speed;  // T_c = R_dot / |R_dot|, SPEC 4.9
}

void MeasuredMotion::calc_U(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(T_ref_).dot(ev.input(R_dot_));  // U = T(s_hat) . R_dot, Appendix B
}

MeasuredResize::MeasuredResize(std::string id, double alpha, double min_speed)
    : Block(std::move(id), "MeasuredResize"), alpha_(alpha), min_speed_(min_speed) {
  checks::finite("alpha", alpha);
  positive("min_speed", min_speed, "m/s");
  l_c_ = declare_input("l_c", engine::Shape::scalar(), "m", "measured size");
  l_dot_ = declare_input("l_dot", engine::Shape::scalar(), "m/s", "its time rate");
  U_ = declare_input("U", engine::Shape::scalar(), "m/s", "speed along the reference path");
  declare_output("E_c", engine::Shape::vector(2), &MeasuredResize::calc_E, {l_c_}, "m, rad",
                 "[l_c, alpha]");
  declare_output("dE_c", engine::Shape::vector(2), &MeasuredResize::calc_dE, {l_dot_, U_},
                 "-, rad/m", "[dl/ds, 0] (0 while |U| < min_speed)");
}

void MeasuredResize::calc_E(const engine::Eval& ev, engine::VectorRef y) const {
  y << ev.input(l_c_)[0], alpha_;  // E_c = [l_c, alpha]
}

void MeasuredResize::calc_dE(const engine::Eval& ev, engine::VectorRef y) const {
  const double U = ev.input(U_)[0];
  y << (std::abs(U) < min_speed_ ? 0.0 : ev.input(l_dot_)[0] / U), 0.0;  // dl/ds = l_dot / U
}

}  // namespace blocks

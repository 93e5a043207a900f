#include "blocks/cobot/feedback.h"

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/model/eval.h"

namespace blocks {
namespace {

void positive(const char* name, double v, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw engine::ParameterError(name, std::string("attribute '") + name + "': expected > 0 " +
                                           unit + ", got " + checks::num(v));
}

}  // namespace

WorkspaceFeedback::WorkspaceFeedback(std::string id, const Eigen::Vector3d& G1,
                                     const Eigen::Vector3d& G2, double L, bool tangent_sign)
    : Block(std::move(id), "WorkspaceFeedback"), G1_(G1), G2_(G2), L_(L), sign_(tangent_sign) {
  checks::finite("G1", Eigen::MatrixXd(G1));
  checks::finite("G2", Eigen::MatrixXd(G2));
  positive("L", L, "m");
  R_ref_ = declare_input("R_ref", engine::Shape::vector(3), "m");
  T_ref_ = declare_input("T_ref", engine::Shape::vector(3), "-");
  R_c_ = declare_input("R_c", engine::Shape::vector(3), "m");
  T_c_ = declare_input("T_c", engine::Shape::vector(3), "-");
  U_ = declare_input("U", engine::Shape::scalar(), "m/s");  // read only with tangent_sign
  declare_output("dkN", engine::Shape::vector(3), &WorkspaceFeedback::calc, engine::Feedthrough::all(), "1/m");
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
  E_ref_ = declare_input("E_ref", engine::Shape::vector(2), "m, rad");
  E_c_ = declare_input("E_c", engine::Shape::vector(2), "m, rad");
  if (damping_) {
    dE_ref_ = declare_input("dE_ref", engine::Shape::vector(2), "-, rad/m");
    dE_c_ = declare_input("dE_c", engine::Shape::vector(2), "-, rad/m");
  }
  declare_output("ddE_fb", engine::Shape::vector(2), &ResizeFeedback::calc, engine::Feedthrough::all(), "1/m, rad/m^2");
}

void ResizeFeedback::calc(const engine::Eval& ev, engine::VectorRef y) const {
  y = G3_ / (L_ * L_) * (ev.input(E_ref_) - ev.input(E_c_));  // eq. (6.5) = S-65
  if (damping_)
    y += G4_ / L_ * (ev.input(dE_ref_) - ev.input(dE_c_));  // damping (not in thesis)
}

MeasuredMotion::MeasuredMotion(std::string id, double min_speed)
    : Block(std::move(id), "MeasuredMotion"), min_speed_(min_speed) {
  positive("min_speed", min_speed, "m/s");
  R_dot_ = declare_input("R_dot", engine::Shape::vector(3), "m/s");
  T_ref_ = declare_input("T_ref", engine::Shape::vector(3), "-");
  declare_output("T_c", engine::Shape::vector(3), &MeasuredMotion::calc_T, engine::Feedthrough::all(), "-");
  declare_output("U", engine::Shape::scalar(), &MeasuredMotion::calc_U, engine::Feedthrough::all(), "m/s");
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
  l_c_ = declare_input("l_c", engine::Shape::scalar(), "m");
  l_dot_ = declare_input("l_dot", engine::Shape::scalar(), "m/s");
  U_ = declare_input("U", engine::Shape::scalar(), "m/s");
  declare_output("E_c", engine::Shape::vector(2), &MeasuredResize::calc_E, {l_c_}, "m, rad");
  declare_output("dE_c", engine::Shape::vector(2), &MeasuredResize::calc_dE, {l_dot_, U_},
                 "-, rad/m");
}

void MeasuredResize::calc_E(const engine::Eval& ev, engine::VectorRef y) const {
  y << ev.input(l_c_)[0], alpha_;  // E_c = [l_c, alpha]
}

void MeasuredResize::calc_dE(const engine::Eval& ev, engine::VectorRef y) const {
  const double U = ev.input(U_)[0];
  y << (std::abs(U) < min_speed_ ? 0.0 : ev.input(l_dot_)[0] / U), 0.0;  // dl/ds = l_dot / U
}

}  // namespace blocks

#include "blocks/cobot/forced_resize.h"

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/model/eval.h"

namespace blocks {

// ---- DiscAngle -----------------------------------------------------------------------------

DiscAngle::DiscAngle(std::string id, double c_amp, double c_freq, double c_off)
    : Block(std::move(id), "DiscAngle"),
      disc_{checks::finite("c_amp", c_amp), checks::finite("c_freq", c_freq),
            checks::finite("c_off", c_off)} {
  s_ = declare_input("s", engine::Shape::scalar(), "m");
  declare_output("beta", engine::Shape::scalar(), &DiscAngle::calc_beta, {s_}, "rad");
  declare_output("dbeta", engine::Shape::scalar(), &DiscAngle::calc_dbeta, {s_}, "rad/m");
  declare_output("ddbeta", engine::Shape::scalar(), &DiscAngle::calc_ddbeta, {s_}, "rad/m^2");
}

void DiscAngle::calc_beta(const engine::Eval& ev, engine::VectorRef y) const {
  double beta = 0.0, beta_p = 0.0, beta_pp = 0.0;
  disc_.eval(ev.input(s_)[0], beta, beta_p, beta_pp);
  y[0] = beta;  // beta(s), eq. (5.70) / S-59
}

void DiscAngle::calc_dbeta(const engine::Eval& ev, engine::VectorRef y) const {
  double beta = 0.0, beta_p = 0.0, beta_pp = 0.0;
  disc_.eval(ev.input(s_)[0], beta, beta_p, beta_pp);
  y[0] = beta_p;  // beta', S-59
}

void DiscAngle::calc_ddbeta(const engine::Eval& ev, engine::VectorRef y) const {
  double beta = 0.0, beta_p = 0.0, beta_pp = 0.0;
  disc_.eval(ev.input(s_)[0], beta, beta_p, beta_pp);
  y[0] = beta_pp;  // beta'', S-59
}

// ---- SwashPlate ----------------------------------------------------------------------------

SwashPlate::SwashPlate(std::string id, double d_r, double d_c)
    : Block(std::move(id), "SwashPlate"), mechanism_{d_r, d_c} {
  if (!(d_r > 0.0) || !std::isfinite(d_r))
    throw engine::ParameterError(
        "d_r", "attribute 'd_r': expected a rod length > 0 m, got " + checks::num(d_r));
  if (!(d_c > 0.0 && d_c < d_r))
    throw engine::ParameterError(
        "d_c", "attribute 'd_c': expected a crank radius 0 < d_c < d_r = " + checks::num(d_r) +
                   " m, got " + checks::num(d_c) +
                   " (with d_c >= d_r, l(beta) of eq. (3.5) is undefined where |sin beta| > "
                   "d_r/d_c: the crank cannot turn fully)");
  beta_ = declare_input("beta", engine::Shape::scalar(), "rad");
  dbeta_ = declare_input("dbeta", engine::Shape::scalar(), "rad/m");
  ddbeta_ = declare_input("ddbeta", engine::Shape::scalar(), "rad/m^2");
  declare_output("l", engine::Shape::scalar(), &SwashPlate::calc_l, {beta_}, "m");
  declare_output("dl", engine::Shape::scalar(), &SwashPlate::calc_dl, {beta_, dbeta_}, "-");
  declare_output("ddl", engine::Shape::scalar(), &SwashPlate::calc_ddl, {beta_, dbeta_, ddbeta_},
                 "1/m");
}

void SwashPlate::calc_l(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = mechanism_.l(ev.input(beta_)[0]);  // l(beta), eq. (3.5) / S-5
}

void SwashPlate::calc_dl(const engine::Eval& ev, engine::VectorRef y) const {
  const double beta = ev.input(beta_)[0];
  y[0] = mechanism_.l_b(beta) * ev.input(dbeta_)[0];  // l' = l_b beta', S-6, S-8
}

void SwashPlate::calc_ddl(const engine::Eval& ev, engine::VectorRef y) const {
  const double beta = ev.input(beta_)[0];
  const double beta_p = ev.input(dbeta_)[0];
  y[0] = mechanism_.l_bb(beta) * beta_p * beta_p  // l'' = l_bb beta'^2 + l_b beta'', S-7, S-8
         + mechanism_.l_b(beta) * ev.input(ddbeta_)[0];
}

// ---- ResizeAssemble ------------------------------------------------------------------------

ResizeAssemble::ResizeAssemble(std::string id, double alpha)
    : Block(std::move(id), "ResizeAssemble"), alpha_(checks::finite("alpha", alpha)) {
  l_ = declare_input("l", engine::Shape::scalar(), "m");
  dl_ = declare_input("dl", engine::Shape::scalar(), "-");
  ddl_ = declare_input("ddl", engine::Shape::scalar(), "1/m");
  declare_output("E", engine::Shape::vector(2), &ResizeAssemble::calc_E, {l_}, "m, rad");
  declare_output("dE", engine::Shape::vector(2), &ResizeAssemble::calc_dE, {dl_}, "-, rad/m");
  declare_output("ddE", engine::Shape::vector(2), &ResizeAssemble::calc_ddE, {ddl_},
                 "1/m, rad/m^2");
}

void ResizeAssemble::calc_E(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(l_)[0];  // E_i = [l, alpha_i], Fig 5.17
  y[1] = alpha_;
}

void ResizeAssemble::calc_dE(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(dl_)[0];  // E_i' = [l', 0] (alpha_i constant)
  y[1] = 0.0;
}

void ResizeAssemble::calc_ddE(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(ddl_)[0];  // E_i'' = [l'', 0]
  y[1] = 0.0;
}

}  // namespace blocks

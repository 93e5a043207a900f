#include "blocks/cobot/forced_resize.h"

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDiscAngleRegistration{
    {.type = "DiscAngle",
     .category = "cobot",
     .summary = "Swash-plate disc angle beta(s) and its derivatives (forced resize)",
     .params = {{"c_amp", "double", "0.1", "rad", "amplitude", "", "finite"},
                {"c_freq", "double", "3", "rad/m", "spatial frequency", "", "finite"},
                {"c_off", "double", "0.2", "rad", "offset", "", "finite"}},
     .equation = "beta = c_amp sin(c_freq s) + c_off, beta' = c_amp c_freq cos(c_freq s), "
                 "beta'' = -c_amp c_freq^2 sin(c_freq s)",
     .reference = "Fig 5.17; (5.70) / S-59; units ER-11 reading A",
     .notes = "Stateless; feeds through from s."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double amp = p.get<double>("c_amp");
      const double freq = p.get<double>("c_freq");
      return std::make_unique<DiscAngle>(id, amp, freq, p.get<double>("c_off"));
    }};

const engine::BlockRegistration kSwashPlateRegistration{
    {.type = "SwashPlate",
     .category = "cobot",
     .summary = "Swash-plate slider-crank: size l(beta) and its chain-rule derivatives",
     .params = {{"d_r", "double", "0.1475", "m", "connecting-rod length (> 0)", "", "> 0"},
                {"d_c", "double", "0.125", "m",
                 "crank radius, 0 < d_c < d_r (else l is undefined for some beta)", "",
                 "0 < d_c < d_r"}},
     .equation = "l = d_r sqrt(1 - d_c^2 sin^2 beta / d_r^2) + d_c cos beta; dl = l_b dbeta; "
                 "ddl = l_bb dbeta^2 + l_b ddbeta",
     .reference = "Fig 5.17, Fig 7.4; (3.5) / S-5, S-6, S-7, S-8",
     .notes = "Stateless. l feeds through from beta, dl from beta and dbeta, ddl from all. "
              "The chain rule holds for any parameter: time derivatives in, time "
              "derivatives out."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double d_r = p.get<double>("d_r");
      return std::make_unique<SwashPlate>(id, d_r, p.get<double>("d_c"));
    }};

const engine::BlockRegistration kResizeAssembleRegistration{
    {.type = "ResizeAssemble",
     .category = "cobot",
     .summary = "Assemble E_i = [l, alpha], E_i' = [l', 0], E_i'' = [l'', 0]",
     .params = {{"alpha", "double", "", "rad", "module angle alpha_i (constant)", "-pi/6",
                 "finite"}},
     .equation = "E = [l, alpha], dE = [dl, 0], ddE = [ddl, 0]",
     .reference = "Fig 5.17 (Assemble); SPEC 4.7",
     .notes = "Stateless; E feeds through from l, dE from dl, ddE from ddl."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<ResizeAssemble>(id, p.require<double>("alpha"));
    }};

// ---- DiscAngle -----------------------------------------------------------------------------

DiscAngle::DiscAngle(std::string id, double c_amp, double c_freq, double c_off)
    : Block(std::move(id), "DiscAngle"),
      disc_{checks::finite("c_amp", c_amp), checks::finite("c_freq", c_freq),
            checks::finite("c_off", c_off)} {
  s_ = declare_input("s", engine::Shape::scalar(), "m", "arc length");
  declare_output("beta", engine::Shape::scalar(), &DiscAngle::calc_beta, {s_}, "rad", "beta");
  declare_output("dbeta", engine::Shape::scalar(), &DiscAngle::calc_dbeta, {s_}, "rad/m",
                 "beta'");
  declare_output("ddbeta", engine::Shape::scalar(), &DiscAngle::calc_ddbeta, {s_}, "rad/m^2",
                 "beta''");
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
  beta_ = declare_input("beta", engine::Shape::scalar(), "rad", "disc (crank) angle");
  dbeta_ = declare_input("dbeta", engine::Shape::scalar(), "rad/m",
                         "beta' (or beta_dot in rad/s, Fig 7.4)");
  ddbeta_ = declare_input("ddbeta", engine::Shape::scalar(), "rad/m^2", "beta'' (or beta_ddot)");
  declare_output("l", engine::Shape::scalar(), &SwashPlate::calc_l, {beta_}, "m", "l(beta)");
  declare_output("dl", engine::Shape::scalar(), &SwashPlate::calc_dl, {beta_, dbeta_}, "-",
                 "l' = l_b beta' (or l_dot in m/s)");
  declare_output("ddl", engine::Shape::scalar(), &SwashPlate::calc_ddl, {beta_, dbeta_, ddbeta_},
                 "1/m", "l'' = l_bb beta'^2 + l_b beta''");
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
  l_ = declare_input("l", engine::Shape::scalar(), "m", "size l");
  dl_ = declare_input("dl", engine::Shape::scalar(), "-", "l'");
  ddl_ = declare_input("ddl", engine::Shape::scalar(), "1/m", "l''");
  declare_output("E", engine::Shape::vector(2), &ResizeAssemble::calc_E, {l_}, "m, rad",
                 "E_i = [l_i, alpha_i]");
  declare_output("dE", engine::Shape::vector(2), &ResizeAssemble::calc_dE, {dl_}, "-, rad/m",
                 "E_i' = [l_i', 0]");
  declare_output("ddE", engine::Shape::vector(2), &ResizeAssemble::calc_ddE, {ddl_},
                 "1/m, rad/m^2", "E_i'' = [l_i'', 0]");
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

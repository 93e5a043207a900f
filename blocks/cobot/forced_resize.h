#pragma once
/// Forced-resize reference generator of Fig 5.17: disc angle -> swash plate -> assemble.
/// The same SwashPlate converts the measured disc angle to the size in Fig 7.4.
///
/// DiscAngle, eq. (5.70) / S-59, units of ER-11 reading A:
///
///   beta = c_amp sin(c_freq s) + c_off,  beta' = c_amp c_freq cos(c_freq s),
///   beta'' = -c_amp c_freq^2 sin(c_freq s)
///
///   s (arc length) in; beta (the swash-plate, crank, angle), beta', beta'' out.
///
///   parameters c_amp [rad] 0.1, c_freq [rad/m] 3, c_off [rad] 0.2 (E-5.4.2). Feeds through.
///
/// SwashPlate (the slider-crank of SPEC 2.2), eq. (3.5) / S-5, S-6, S-7, chain rule S-8, with
/// k = d_c/d_r and D = sqrt(1 - k^2 sin^2 beta):
///
///   l    = d_r sqrt(1 - d_c^2 sin^2(beta)/d_r^2) + d_c cos(beta)        eq. (3.5) / S-5
///   l_b  = -d_c sin(beta) (1 + k cos(beta)/D)                                       S-6
///   l_bb = -d_c cos(beta) - d_c k (cos(2 beta)/D + k^2 sin^2(beta) cos^2(beta)/D^3) S-7
///   dl = l_b dbeta,   ddl = l_bb dbeta^2 + l_b ddbeta                                S-8
///
///   beta, beta', beta'' in (rad, rad/m, rad/m^2, or the time derivatives in rad/s, rad/s^2);
///   l(beta), l', l'' out (m, m/m, 1/m, or m/s, m/s^2 from time derivatives).
///
///   parameters d_r [m] 0.1475 (rod), d_c [m] 0.125 (crank), 0 < d_c < d_r: then
///   k sin(beta) < 1 for every beta, so the rod angle gamma = asin(k sin beta) (S-2) and D > 0
///   exist everywhere and l in [d_r - d_c, d_r + d_c]. (With d_c >= d_r the crank could not
///   turn fully: l is undefined where |sin beta| > d_r/d_c; such values are rejected.)
///   The chain rule holds for any parameter: feed beta_dot into dbeta (and beta_ddot into
///   ddbeta) and get l_dot (and l_ddot), as Fig 7.4 does with time derivatives.
///   Feedthrough: l from beta; dl from beta, dbeta; ddl from all three.
///
/// ResizeAssemble (Fig 5.17 "Assemble"): E_i = [l, alpha], E_i' = [l', 0], E_i'' = [l'', 0]
/// (alpha_i constant, SPEC 4.7).
///
///   parameter alpha [rad] (required). Feedthrough: E from l, dE from dl, ddE from ddl.
///
/// All three are stateless and allocation-free.

#include <string>

#include "blocks/cobot/references.h"
#include "engine/model/block.h"

namespace blocks {

class DiscAngle final : public engine::Block {
 public:
  DiscAngle(std::string id, double c_amp, double c_freq, double c_off);

 private:
  void calc_beta(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_dbeta(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_ddbeta(const engine::Eval& ev, engine::VectorRef y) const;

  cobot::DiscAngle disc_;
  engine::InputPort s_;
};

class SwashPlate final : public engine::Block {
 public:
  /// Throws engine::ParameterError unless 0 < d_c < d_r (finite).
  SwashPlate(std::string id, double d_r, double d_c);

 private:
  void calc_l(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_dl(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_ddl(const engine::Eval& ev, engine::VectorRef y) const;

  cobot::Mechanism mechanism_;
  engine::InputPort beta_, dbeta_, ddbeta_;
};

class ResizeAssemble final : public engine::Block {
 public:
  /// alpha: module angle alpha_i [rad].
  ResizeAssemble(std::string id, double alpha);

 private:
  void calc_E(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_dE(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_ddE(const engine::Eval& ev, engine::VectorRef y) const;

  double alpha_;
  engine::InputPort l_, dl_, ddl_;
};

}  // namespace blocks

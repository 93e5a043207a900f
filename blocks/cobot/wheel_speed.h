#pragma once
/// Wheel speed from the workspace speed and the speed ratio.
///
///   u_i = U ds_i/ds = U / σ_i                          eq. (4.14) corrected (ER-2) / S-24
///
/// U = ds/dt is the workspace speed (signed), σ_i = ds/ds_i the speed ratio of eq. (4.13)
/// corrected / S-23, u_i = ds_i/dt the wheel speed (signed like U, SPEC 3.7).
///
/// The printed (4.14) reads u_i = U ds/ds_i; it gives the right number only together with the
/// printed exponent of (4.13) (ER-1, ER-2). σ_i comes from WheelTangent and is > 0 there.
/// Stateless. u_i feeds through from both inputs. Throws std::domain_error if σ_i is not
/// finite and > 0 (the wheel's path speed |v_i| = 1/σ_i would be undefined).

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class WheelSpeed final : public engine::Block {
 public:
  explicit WheelSpeed(std::string id) : Block(std::move(id), "WheelSpeed") {
    U_ = declare_input("U", engine::Shape::scalar(), "m/s", "workspace speed");
    sigma_ = declare_input("sigma_i", engine::Shape::scalar(), "-", "ds/ds_i from WheelTangent");
    declare_output("u_i", engine::Shape::scalar(), &WheelSpeed::calc_u, {U_, sigma_}, "m/s",
                   "wheel speed ds_i/dt");
  }

 private:
  void calc_u(const engine::Eval& ev, engine::VectorRef u) const {
    const double sigma = ev.input(sigma_)[0];
    if (!(sigma > 0.0) || !std::isfinite(sigma))
      throw std::domain_error("sigma_i = ds/ds_i must be finite and > 0, got " +
                              std::to_string(sigma) + " (connect it to WheelTangent.sigma_i)");
    u[0] = ev.input(U_)[0] / sigma;  // u_i = U / sigma_i, eq. (4.14) corrected / S-24
  }

  engine::InputPort U_, sigma_;
};

}  // namespace blocks

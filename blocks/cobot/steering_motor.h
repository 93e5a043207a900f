#pragma once
/// SteeringMotor: first-order model of the steering drives, the plant side of the steering
/// inner loop of Fig 7.5 (SPEC 4.13). Appendix B (P-7) steers ideally by default; this block
/// replaces ideal steering when the loop of Fig 7.5 is simulated. The dissertation gives no
/// motor data (ER-30): the time constant and gain are parameters, the defaults are proposals.
///
///   τ ω̇_i = K cmd_i − ω_i,     φ̇_i^C = ω_i                      per wheel (element-wise)
///
/// Parameters: tau [s] > 0 (0.02; not given in the thesis, ER-30), gain K [rad/s per unit
/// command] (1), phi0 [rad] (0; a scalar is broadcast, a vector fixes n; or "port": the
/// angles are set from input 'phi0' at the first major step, e.g. the nominal reference angles
/// at ŝ(0), Appendix B initialisation), omega0 [rad/s] (0).
/// States "phi_c" (n) and "omega" (n). No feedthrough: both outputs are states. With
/// phi0 = "port", memory "ic_loaded" records the load at t0; 'phi0' has no feedthrough (it
/// acts through the major step).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class SteeringMotor final : public engine::Block {
 public:
  /// Every field is given by the factory (the defaults are the datasheet's).
  struct Params {
    double tau = 0.0;         ///< s
    double gain = 0.0;        ///< rad/s per unit command
    Eigen::VectorXd phi0;     ///< initial angles (a placeholder scalar with phi0_port)
    Eigen::VectorXd omega0;   ///< initial rates
    bool phi0_port = false;   ///< phi0 from the input 'phi0' at t0
  };

  SteeringMotor(std::string id, Params p);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_phi(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_omega(const engine::Eval& ev, engine::VectorRef y) const;

  Params p_;
  engine::InputPort cmd_, phi0_in_;
  engine::OutputPort phi_out_;
  engine::StateSlot phi_, omega_;
  engine::ModeSlot ic_loaded_;
};

}  // namespace blocks

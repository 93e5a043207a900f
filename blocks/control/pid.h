#pragma once
/// Pid: parallel PID controller with a filtered derivative, output limits and clamping
/// anti-windup (Simulink's PID Controller, parallel form). Used per wheel in the steering
/// inner loop of Fig 7.5 (SPEC 4.13, S-77: cmd_i = sat(PID_i(e_i))); gains, filter and
/// limits are not given in the dissertation (ER-30), so all are parameters.
///
///   v = Kp e + I + D                                  unsaturated output
///   I' = Ki e            (0 while clamped),   I(0) = x0          integral term
///   D  = N (Kd e − F),   F' = D,              F(0) = 0           D(s) = Kd N s / (s + N)
///   u  = sat(v, lower, upper)
///
///   Clamping (Simulink's "clamping" anti-windup): the integrator stops while the output is
///   saturated and the integrand Ki e has the sign of the saturation (it would drive v
///   further out): clamped ⇔ (v > upper ∧ Ki e > 0) ∨ (v < lower ∧ Ki e < 0).
///   anti_windup = none: the integrator always integrates (it winds up).
///
///   Discrete (period T > 0; Simulink's discrete PID with forward-Euler integrator and filter):
///   v[k] = Kp e[k] + I[k] + D[k],   D[k] = N (Kd e[k] − F[k]),   u[k] = sat(v[k])
///   I[k+1] = I[k] + T Ki e[k]  (unless clamped at k),   F[k+1] = F[k] + T D[k]
///   The forward-Euler filter is stable only for N T < 2; larger values are rejected.
///
/// Input e: the control error; output u: the saturated command.
///
/// One block with state (not a sub-diagram of primitives), so that the clamp can see v, e and
/// the integrator together. Element-wise: n independent controllers with the same gains (n
/// from e, or from a vector x0; scalar by default).
/// States (continuous form: CVODE-integrated; discrete form: discrete states updated after the
/// outputs at each hit): "integral" I (n, initial x0, a scalar is broadcast; in units of u,
/// like Simulink's integrator initial condition) always; "filter" F (n, initial 0) only when
/// Kd ≠ 0.
/// Continuous limits (a finite lower or upper): memory "saturation" per element (0 linear,
/// +1 at upper, −1 at lower) and zero crossings "upper" (v − upper) and "lower" (v − lower),
/// so that the switch is located by the solver and u is a smooth function inside each step
/// (between major steps u = v in the linear mode even if v overshoots a limit slightly before
/// the crossing is located). With clamping and Ki ≠ 0 also memory "clamped" and zero crossing
/// "integrand" (Ki e while saturated, else the constant 1), which locates the release of the
/// clamp. All modes are decided at major steps from the crossing directions and the signs.
/// A trajectory that slides along a limit (the clamp releasing and re-engaging at once) gives
/// one located event per switch, as in Simulink; the discrete form has no such events.
/// Discrete limits need no modes: u[k] = clamp(v[k]) and the clamp test uses v[k], e[k].
/// Feedthrough e → u exactly when Kp ≠ 0 or Kd ≠ 0 (both forms: v uses e now through Kp e and
/// N Kd e); a pure I controller (Kp = Kd = 0) does not feed through (u = sat(I)), so it may
/// close a loop around a plant with feedthrough.
/// The calc functions do not allocate.

#include <limits>
#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class Pid final : public engine::Block {
 public:
  enum class AntiWindup { kNone, kClamping };

  struct Params {
    double kp = 0.0, ki = 0.0, kd = 0.0;  ///< gains [-], [1/s], [s]
    double n = 100.0;                     ///< derivative filter coefficient N [1/s], > 0
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    AntiWindup anti_windup = AntiWindup::kClamping;
    double period = 0.0;  ///< s; 0: continuous, > 0: discrete (forward Euler)
    double offset = 0.0;  ///< s, discrete only
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(1);  ///< initial integral term
  };

  Pid(std::string id, Params p);

  const Params& params() const { return p_; }
  bool discrete() const { return p_.period > 0.0; }

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// Exact in the current modes: ∂v/∂e = Kp + N Kd, ∂v/∂I = 1, ∂v/∂F = −N; u = v in the
  /// linear region, a limit (slope 0) when saturated; I' = Ki e (0 while clamped),
  /// F' = N (Kd e − F); discrete I⁺ = I + T Ki e (I while clamped), F⁺ = F + T N (Kd e − F).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;
  /// The unsaturated output v exactly at a limit: the side the saturation takes.
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_u(const engine::Eval& ev, engine::VectorRef u) const;
  // Unsaturated output v = Kp e + I + N (Kd e − F) of one element.
  double v_of(double e, double integral, double filter) const;
  double integral_of(const engine::Eval& ev, Eigen::Index i) const;
  double filter_of(const engine::Eval& ev, Eigen::Index i) const;

  Params p_;
  bool limited_ = false, has_filter_ = false, clamp_modes_ = false;
  engine::InputPort e_;
  engine::OutputPort u_;
  engine::StateSlot integral_, filter_;
  engine::DiscreteSlot dintegral_, dfilter_;
  engine::ModeSlot saturation_, clamped_;
  engine::ZeroCrossingSlot upper_zc_, lower_zc_, integrand_zc_;
};

}  // namespace blocks

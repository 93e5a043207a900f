#pragma once
/// CubicTrajectory, QuinticTrajectory: point-to-point polynomials per coordinate, vector-valued
/// (Doc B section 2.6; SPEC 8.4; math in polynomial.h). Used in joint space (section 2.6) and
/// per Cartesian coordinate (section 2.7, Fig 2.14 planner; EK-18).
///
///   tau = t - t0;   q(tau) = sum_k a_k tau^k for 0 <= tau <= tf
///   cubic   K-13: a0 = q0, a1 = v0, a2 = 3(qf-q0)/tf^2 - (2 v0 + vf)/tf,
///                 a3 = -2(qf-q0)/tf^3 + (v0 + vf)/tf^2       (v0 = vf = 0: K-13 as printed)
///   quintic K-14 (= the K-15 linear solve; EK-15): q0, qf, v0, vf, a0, af
///   before t0: q = q0; after t0 + tf: q = q(tf) = qf (holds the end value); qd = qdd = 0 there
///
/// Outputs q(t), qd = dq/dt and qdd = d2q/dt2. Boundary values q0, qf, v0, vf (both), a0, af
/// (quintic) and the move time tf are parameters (vectors; a scalar is broadcast) or, when
/// listed in `ports` (e.g. ports="q0 qf"), inputs of the same name read at every evaluation
/// (n-vectors; tf a scalar > 0). n comes from the longest parameter vector or from the inputs.
/// Stateless; the outputs feed through from every input.

#include <array>
#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks::arm {

class PolyTrajectory final : public engine::Block {
 public:
  enum class Kind { kCubic, kQuintic };
  /// Boundary values in this order; tf last.
  enum Value { kQ0, kQf, kV0, kVf, kA0, kAf, kTf, kNumValues };
  static const std::array<const char*, kNumValues> kNames;

  struct Params {
    Kind kind = Kind::kCubic;
    std::array<Eigen::VectorXd, kNumValues> value;  ///< parameter values (ignored for ports)
    std::array<bool, kNumValues> port{};            ///< true: read from the input of that name
    double t0 = 0.0;                                ///< s, start of the move (finite)
  };

  PolyTrajectory(std::string id, Params p);
  void infer_sizes(engine::SizeContext& ctx) const override;

 private:
  void calc_q(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_qd(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_qdd(const engine::Eval& ev, engine::VectorRef y) const;
  template <class F>
  void each(const engine::Eval& ev, engine::VectorRef y, F pick) const;

  Params p_;
  std::array<engine::InputPort, kNumValues> in_;
  engine::OutputPort q_, qd_, qdd_;
};

}  // namespace blocks::arm

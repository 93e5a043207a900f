#pragma once
/// DiscreteFilter: an IIR/FIR filter in ascending powers of z^-1, element-wise, as
/// scipy.signal.lfilter(num, den, u).
///
///   H(z) = (b0 + b1 z^-1 + ... + bM z^-M) / (a0 + a1 z^-1 + ... + aN z^-N),   a0 ≠ 0
///
/// num and den are padded with zeros to the same length L = max(M, N) + 1 and normalised by
/// a0. Computed in direct form II transposed, the arithmetic of lfilter, per channel:
///   y[k] = z1[k] + b0 u[k]
///   z_i[k+1] = z_(i+1)[k] + b_i u[k] − a_i y[k]   (i = 1..L−1, z_L = 0)
/// Discrete state z: L − 1 per input element, zero initially (lfilter's zi = 0). out feeds
/// through from in only when b0 ≠ 0. Sample time (period, offset).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class DiscreteFilter final : public engine::Block {
 public:
  DiscreteFilter(std::string id, const Eigen::VectorXd& num, const Eigen::VectorXd& den,
                 double period, double offset);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  /// Exact, per channel (direct form II transposed): y = z0 + b0 u,
  /// z⁺[i] = z[i+1] + b[i+1] u - a[i+1] y.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd a_, b_;  // normalised, padded to the same length L
  int n_ = 0;              // L - 1 states per channel
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::DiscreteSlot z_;
};

}  // namespace blocks

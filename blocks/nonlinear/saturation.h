#pragma once
/// Saturation: limits the input to [lower, upper], element-wise.
///
///   y = lower   (region −1)       y = u   (region 0)       y = upper   (region +1)
///
/// Memory "region" per element (−1, 0, +1, initially 0) selects the branch; zero crossings
/// "lower" (u − lower) and "upper" (u − upper) locate the edges. The region changes only at
/// major steps (from a located crossing, else from u), so within a solver step the output is
/// one smooth branch, as Simulink's zero-crossing mode. lower and upper are scalars or vectors
/// of the input's size. Stateless otherwise; out feeds through from in.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class Saturation final : public engine::Block {
 public:
  /// lower <= upper element-wise; each a scalar or an n-vector.
  Saturation(std::string id, Eigen::VectorXd lower, Eigen::VectorXd upper);
  Saturation(std::string id, double lower, double upper)
      : Saturation(std::move(id), Eigen::VectorXd::Constant(1, lower),
                   Eigen::VectorXd::Constant(1, upper)) {}

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Slope 1 in region 0, 0 in a saturated region (the region memory, as calc_y).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// An input exactly at a limit: the limit and the side the region memory takes.
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  double lo(Eigen::Index i) const { return lower_[lower_.size() == 1 ? 0 : i]; }
  double hi(Eigen::Index i) const { return upper_[upper_.size() == 1 ? 0 : i]; }

  Eigen::VectorXd lower_, upper_;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::ModeSlot region_;
  engine::ZeroCrossingSlot lower_zc_, upper_zc_;
};

}  // namespace blocks

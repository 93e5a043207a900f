#pragma once
/// Gain: multiplies the input by a scalar, element-wise by a vector, or by a matrix.
///
///   k scalar            y = k u             u any shape, y the shape of u
///   k n-vector [a b c]  y = k .* u          u of size n (or a scalar: y = k u), y size n
///   k r x c, c > 1      y = K u             u of size c, y of size r
///
/// A bracket row literal "[a b c]" reads as an n x 1 column (engine/loading/expression.h), hence the
/// element-wise rule for vectors (Simulink's default "K.*u"); write a matrix with ';' rows.
/// Stateless; out feeds through from in.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class Gain final : public engine::Block {
 public:
  Gain(std::string id, Eigen::MatrixXd k);
  Gain(std::string id, double k) : Gain(std::move(id), Eigen::MatrixXd::Constant(1, 1, k)) {}

  void infer_sizes(engine::SizeContext& ctx) const override;
  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: the derivative of the kernel (blocks/jacobian_kernels.h).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  enum class Kind { kScalar, kElementwise, kMatrix };
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::MatrixXd k_;
  Kind kind_;
  engine::InputPort in_;
  engine::OutputPort out_;
};

}  // namespace blocks

#pragma once
/// Constant: a fixed scalar, vector or matrix.
///
///   y = value
///
/// Stateless, no inputs, constant sample time (computed once before the run).

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class Constant final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// value: any r x c matrix (an n x 1 value is an n-vector). Non-finite entries are rejected.
  Constant(std::string id, Eigen::MatrixXd value);

  engine::Kernel kernel(engine::OutputPort) const override;
 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::MatrixXd value_;
};

}  // namespace blocks

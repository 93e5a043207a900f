#pragma once
/// Selector: picks elements of a vector by 1-based index (repeats and any order allowed).
///
///   y[j] = u[indices[j]]
///
/// The input needs at least max(indices) elements. Matrix inputs are indexed column-major. Stateless; out feeds through from in.

#include <string>
#include <vector>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class Selector final : public engine::Block {
 public:
  /// indices: 1-based, each >= 1 (the upper bound is checked against the input's size).
  Selector(std::string id, std::vector<int> indices);

  void infer_sizes(engine::SizeContext& ctx) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: the derivative of the kernel (blocks/jacobian_kernels.h).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  std::vector<int> indices_;  // 1-based
  engine::InputPort in_;
  engine::OutputPort out_;
};

}  // namespace blocks

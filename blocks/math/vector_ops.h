#pragma once
/// Vector products and the Euclidean norm.
///
///   DotProduct    y = a · b = Σ_k a[k] b[k]
///   CrossProduct  2-D: y = a_x b_y − a_y b_x (scalar);  3-D: y = a × b (3-vector)
///   Norm          y = |u| = sqrt(Σ_k u[k]²)
///
///   DotProduct: a, b of one size n.  CrossProduct: a, b both 2-D or both 3-D.
///
/// Stateless; every output feeds through from every input.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class DotProduct final : public engine::Block {
 public:
  explicit DotProduct(std::string id);
  void infer_sizes(engine::SizeContext& ctx) const override;
  /// ∂y/∂a = b, ∂y/∂b = a.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  engine::InputPort a_, b_;
};

class CrossProduct final : public engine::Block {
 public:
  explicit CrossProduct(std::string id);
  void infer_sizes(engine::SizeContext& ctx) const override;
  /// Bilinear: ∂(a x b)/∂a = -[b]x, ∂(a x b)/∂b = [a]x.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  engine::InputPort a_, b_;
  engine::OutputPort out_;
};

class Norm final : public engine::Block {
 public:
  explicit Norm(std::string id);
  /// ∂|u|/∂u = u / |u|; at u = 0 (no derivative) slope 0 is taken.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  engine::InputPort in_;
};

}  // namespace blocks

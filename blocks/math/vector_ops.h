#pragma once
/// Vector products and the Euclidean norm.
///
///   DotProduct    y = a · b = Σ_k a[k] b[k]
///   CrossProduct  2-D: y = a_x b_y − a_y b_x (scalar);  3-D: y = a × b (3-vector)
///   Norm          y = |u| = sqrt(Σ_k u[k]²)
///
///   block         port  dir  size                   unit  symbol
///   DotProduct    in1   in   inherited n            –     a
///                 in2   in   n                      –     b
///                 out   out  1                      –     a · b
///   CrossProduct  in1   in   2 or 3                 –     a
///                 in2   in   same as in1            –     b
///                 out   out  1 (2-D) or 3 (3-D)     –     a × b
///   Norm          in    in   inherited              –     u
///                 out   out  1                      –     |u|
///
/// Stateless; every output feeds through from every input.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class DotProduct final : public engine::Block {
 public:
  explicit DotProduct(std::string id);
  void infer_sizes(engine::SizeContext& ctx) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  engine::InputPort a_, b_;
};

class CrossProduct final : public engine::Block {
 public:
  explicit CrossProduct(std::string id);
  void infer_sizes(engine::SizeContext& ctx) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  engine::InputPort a_, b_;
  engine::OutputPort out_;
};

class Norm final : public engine::Block {
 public:
  explicit Norm(std::string id);

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  engine::InputPort in_;
};

}  // namespace blocks

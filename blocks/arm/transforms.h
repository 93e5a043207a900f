#pragma once
/// Homogeneous-transform blocks (Doc B section 2.1-2.3; SPEC 8.1, K-1..K-6). All stateless;
/// matrices are column-major signals (a 4 x 4 transform, a 4 x N object matrix).
///
///   MakeTransform      R (3x3), k (3) -> T (4x4)             K-3 (EK-2: [p; 1], not p)
///   ComposeTransform   in1..inN (4x4) -> out = in1 in2 ... inN    K-6 product
///   InvertTransform    in (4x4) -> out = [R^T, -R^T k; 0 1]  K-4 (not a general inverse)
///   ApplyTransform     T (4x4), in (4xN) -> out = T in       K-5 [Object]_n = T [Object]_s
///   CuboidSource       -> out (4x8), the cuboid a x b x c    K-5 (constant)
///   RelativeTransform  links (4x4m) -> out = ^i_nT           K-6 (EK-3)
///   SplitTransform     T (4x4) -> R (3x3), k (3)             K-3
///
/// Every output feeds through from every input.

#include <string>

#include "engine/model/block.h"

namespace blocks::arm {

class MakeTransform final : public engine::Block {
 public:
  explicit MakeTransform(std::string id);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef T) const;
  engine::InputPort R_, k_;
};

class SplitTransform final : public engine::Block {
 public:
  explicit SplitTransform(std::string id);

 private:
  void calc_R(const engine::Eval& ev, engine::VectorRef R) const;
  void calc_k(const engine::Eval& ev, engine::VectorRef k) const;
  engine::InputPort T_;
};

class ComposeTransform final : public engine::Block {
 public:
  ComposeTransform(std::string id, int inputs);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef T) const;
  int n_;
};

class InvertTransform final : public engine::Block {
 public:
  explicit InvertTransform(std::string id);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef T) const;
  engine::InputPort in_;
};

class ApplyTransform final : public engine::Block {
 public:
  explicit ApplyTransform(std::string id);
  void infer_sizes(engine::SizeContext& ctx) const override;

 private:
  void calc(const engine::Eval& ev, engine::VectorRef out) const;
  engine::InputPort T_, in_;
  engine::OutputPort out_;
};

class CuboidSource final : public engine::Block {
 public:
  CuboidSource(std::string id, double a, double b, double c);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef out) const;
  double a_, b_, c_;
};

class RelativeTransform final : public engine::Block {
 public:
  /// ^i_nT from the link transforms ^k_{k+1}T, k = 0..m-1 (m from the input, checked at
  /// compile time: 0 <= i < n <= m).
  RelativeTransform(std::string id, int i, int n);
  void infer_sizes(engine::SizeContext& ctx) const override;

 private:
  void calc(const engine::Eval& ev, engine::VectorRef out) const;
  int i_, n_;
  engine::InputPort links_;
};

}  // namespace blocks::arm

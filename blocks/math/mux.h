#pragma once
/// Mux and Demux: concatenate inputs into one vector, and split a vector into parts.
///
///   Mux     y = [u1; u2; ...; uN]              (matrix inputs flattened column-major)
///   Demux   [y1; y2; ...; yN] = u
///
/// Widths of -1 are inherited from the connection. Demux with `outputs` N splits equally;
/// the input size must then be a multiple of N. Stateless; every output feeds through.

#include <string>
#include <vector>

#include "engine/model/block.h"

namespace blocks {

class Mux final : public engine::Block {
 public:
  /// widths: one entry per input, >= 1, or -1 for inherited.
  Mux(std::string id, std::vector<int> widths);

  void infer_sizes(engine::SizeContext& ctx) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: the derivative of the kernel (blocks/jacobian_kernels.h).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  std::vector<engine::InputPort> in_;
  engine::OutputPort out_;
};

class Demux final : public engine::Block {
 public:
  /// Split into parts of the given widths (each >= 1).
  Demux(std::string id, std::vector<int> widths);
  /// Split equally into `outputs` parts.
  Demux(std::string id, int outputs);

  void infer_sizes(engine::SizeContext& ctx) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: the derivative of the kernel (blocks/jacobian_kernels.h).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void declare_ports(int n);
  void calc_part(int k, const engine::Eval& ev, engine::VectorRef y) const;

  std::vector<int> widths_;  // empty: equal split
  std::vector<int> offset_;  // per output, when widths_ given
  engine::InputPort in_;
  std::vector<engine::OutputPort> out_;
};

}  // namespace blocks

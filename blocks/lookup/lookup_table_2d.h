#pragma once
/// LookupTable2D: y = f(u1, u2) interpolated in a 2-D table (Simulink's 2-D Lookup Table):
/// u1 (in1) is looked up in row_breakpoints, u2 (in2) in column_breakpoints, and
/// table(i, j) is the value at (row_breakpoints[i], column_breakpoints[j]).
///
///   interpolation  linear (default: bilinear) or nearest (a tie goes to the upper point)
///   extrapolation  clip (default: each input held at its end breakpoint) or linear (the end
///                  cells' bilinear surface continued; linear interpolation only)
///
/// Element-wise when in1 and in2 have the same size (a scalar is expanded). Stateless; out
/// feeds through from both inputs. No zero crossings, as Simulink's lookup tables.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class LookupTable2D final : public engine::Block {
 public:
  enum class Interpolation { kLinear, kNearest };
  enum class Extrapolation { kClip, kLinear };

  /// Breakpoints: >= 2, finite, strictly increasing each; table: finite, rows x columns.
  LookupTable2D(std::string id, Eigen::VectorXd row_breakpoints,
                Eigen::VectorXd column_breakpoints, Eigen::MatrixXd table,
                Interpolation interpolation, Extrapolation extrapolation);

  /// f(v1, v2), the interval searches starting at the hints and leaving their answers there.
  double lookup(double v1, double v2, int& row_hint, int& column_hint) const;

  void infer_sizes(engine::SizeContext& ctx) const override;
  std::unique_ptr<engine::BlockScratch> make_scratch() const override;
  /// The bilinear cell's partial derivatives (linear; 0 along a clipped axis), 0 for nearest.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// An input on an interior breakpoint (a kink of the bilinear surface) or on a clipped end.
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  struct Scratch;
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd r_, c_;
  Eigen::MatrixXd t_;
  Interpolation interpolation_;
  Extrapolation extrapolation_;
  engine::InputPort in1_, in2_;
  engine::OutputPort out_;
};

}  // namespace blocks

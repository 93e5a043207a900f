#pragma once
/// LookupTable1D: y = f(u) from a table of breakpoints and values, element-wise (Simulink's
/// 1-D Lookup Table).
///
///   interpolation  linear (default), nearest (a tie goes to the upper point), previous (the
///                  value of the breakpoint at or below u), next (at or above u), cubic (the
///                  not-a-knot spline through the points, as SciPy's CubicSpline)
///   extrapolation  clip (default: the end values outside the breakpoints) or linear (the end
///                  segment's line; with cubic, the line with the spline's end slope)
///
/// Stateless; out feeds through from in. No zero crossings (as Simulink's lookup tables).
/// The search for u's interval starts from the previous answer of the same element, kept in
/// the block's scratch: O(1) while u moves smoothly, O(log n) after a jump.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "blocks/lookup/interp.h"
#include "engine/model/block.h"

namespace blocks {

class LookupTable1D final : public engine::Block {
 public:
  enum class Interpolation { kLinear, kNearest, kPrevious, kNext, kCubic };
  enum class Extrapolation { kClip, kLinear };

  /// breakpoints: >= 2, finite, strictly increasing; table: as many finite values.
  LookupTable1D(std::string id, Eigen::VectorXd breakpoints, Eigen::VectorXd table,
                Interpolation interpolation, Extrapolation extrapolation);

  /// f(v), starting the interval search at `hint` and leaving the interval found there.
  double lookup(double v, int& hint) const;

  std::unique_ptr<engine::BlockScratch> make_scratch() const override;
  /// df/du of the piece the value takes: the active segment's slope (linear), the spline's
  /// (cubic), 0 (nearest, previous, next, and clipped outside the breakpoints).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// An input on a breakpoint where f has a kink or a jump: which side's slope is taken.
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  struct Scratch;
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  /// df/du at v, of the piece lookup(v) evaluates; `interval` receives its interval.
  double slope_at(double v, int& interval) const;

  Eigen::VectorXd x_, y_;
  Eigen::VectorXd slope_;  // (y[i+1] - y[i]) / (x[i+1] - x[i]), per interval
  Interpolation interpolation_;
  Extrapolation extrapolation_;
  interp::CubicSpline spline_;  // cubic only
  double slope_first_ = 0.0, slope_last_ = 0.0;  // of the curve at the end points
  engine::InputPort in_;
};

}  // namespace blocks

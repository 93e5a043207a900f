#pragma once
/// PulseGenerator: a rectangular pulse train of time.
///
///   y(t) = amplitude  for phase_delay + k·period <= t < phase_delay + (k + duty)·period
///          0          otherwise (and for t < phase_delay)
///
/// Edges are numbered n = 0, 1, 2, ...: edge 2k rises at phase_delay + k·period, edge 2k+1
/// falls at phase_delay + k·period + duty·period, each computed from its integer index (never
/// accumulated). Memory "edges" (the number of edges reached, initially 0) is the only thing
/// the output reads: odd means high. It changes only at major steps, when the zero crossing
/// g = t − t_edge(edges) fires or t has reached that edge, so no solver step sees an edge
/// inside it. No inputs, continuous sample time.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class PulseGenerator final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// amplitude finite; period > 0; 0 < duty < 1; phase_delay >= 0 (all finite).
  PulseGenerator(std::string id, double amplitude, double period, double duty, double phase_delay);

  /// Time of edge n (n >= 0): rising for even n, falling for odd n.
  double edge_time(double n) const;

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double amplitude_, period_, duty_, phase_delay_;
  engine::ModeSlot edges_;
  engine::ZeroCrossingSlot next_edge_;
};

}  // namespace blocks

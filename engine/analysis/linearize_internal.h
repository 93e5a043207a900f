#pragma once
/// Shared by the two routes of linearize() (engine/analysis/linearize.h): the input and output
/// points and the operating point they are evaluated at.

#include <string>
#include <vector>

#include "engine/analysis/linearize.h"
#include "engine/running/simulation.h"

namespace engine::linearize_detail {

/// One input or output point: the output it names and its place in u or y.
struct Point {
  std::string address;
  int block = 0, output = 0;
  int offset = 0;  ///< in the signal buffer
  int size = 0;
  int first = 0;  ///< its first element in u or y
};

/// The operating point: `sim` has evaluated the diagram once at (t, x) (its signals are the
/// run's there), the points resolved.
struct Problem {
  const CompiledDiagram& cd;
  Simulation& sim;
  double t = 0.0;
  std::vector<double>& x;  ///< the continuous state; sim's evaluations read it in place
  const std::vector<Point>& in;
  const std::vector<Point>& out;
  int nu = 0, ny = 0;
  double h = 0.0;  ///< period of a discrete model, 0: continuous
  /// an operating point's input values, added to their signals at every evaluation
  std::span<const Simulation::SignalOffset> op_offsets = {};
};

/// A, B, C, D, state names, x and error_estimate of `lm` by composition of local Jacobians.
void compose(const Problem& p, LinearModel& lm);

}  // namespace engine::linearize_detail

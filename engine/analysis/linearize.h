#pragma once
/// linearize(): the A, B, C, D of a compiled diagram around an operating point.
///
///   ẋ = f(t, x, u),  y = g(t, x, u)   ->   A = ∂f/∂x, B = ∂f/∂u, C = ∂g/∂x, D = ∂g/∂u
///
/// An input point is a signal address ("blk.port"): its perturbation du is added to that
/// signal right after its block computes it, so every block that reads it sees u + du; the
/// diagram itself does not change. An output point is a signal address that is read. Vector
/// signals give one input or output per element, named "addr[1]".."addr[n]".
///
/// The operating point is the simulated state at time `at` (0: the initial state, after the
/// first major step as a run starts), with block memory (e.g. a saturation's region) as it is
/// there. The derivatives are central differences with the step h_j = cbrt(eps) max(|v_j|, 1)
/// per variable v_j (a state or an input's value), taken at h_j and h_j / 2 and combined by
/// Richardson extrapolation ((4 D(h/2) - D(h)) / 3); error_estimate is the largest
/// |D(h) - D(h/2)| over every entry of A, B, C and D, an upper estimate of the error of the
/// less accurate of the two (and so of the extrapolated value).
///
/// Continuous diagrams only: a diagram with discrete states or sample rates is refused.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/trim.h"
#include "engine/compiling/compile.h"
#include "engine/running/settings.h"

namespace engine {

struct LinearizeRequest {
  std::vector<std::string> inputs;   ///< signal addresses, B's columns and D's in this order
  std::vector<std::string> outputs;  ///< signal addresses, C's rows and D's in this order
  double at = 0.0;                   ///< operating point time, 0 <= at <= the run's t_end
  /// An operating point (engine/analysis/trim.h) instead of the state at `at`: its states,
  /// and its input values added as constant offsets to their signals.
  std::optional<OperatingPoint> op;
};

struct LinearModel {
  Eigen::MatrixXd A, B, C, D;
  std::vector<std::string> state_names, input_names, output_names;
  double t = 0.0;
  Eigen::VectorXd x;         ///< the operating point's state (state_names' order)
  double sample_time = 0.0;  ///< 0: a continuous model
  double error_estimate = 0.0;
  /// e.g. an input that reaches no state and no output (its columns of B and D are zero)
  std::vector<std::string> warnings;
};

/// The model as JSON: A, B, C, D (lists of rows), states, inputs, outputs (names), t,
/// sample_time, error_estimate; numbers read back to the same doubles (a non-finite one is
/// null). A matrix with no rows is [].
std::string linear_model_json(const LinearModel& m);

/// Throws DiagramError for an address that is not a signal (naming the option and the
/// address), a time outside [0, t_end], a diagram with discrete states or rates, and when
/// the run to `at` fails (with its SimulationError's text); SimulationError when an
/// evaluation at the operating point fails.
LinearModel linearize(std::shared_ptr<const CompiledDiagram> diagram, const RunSettings& settings,
                      const LinearizeRequest& request);

}  // namespace engine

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
/// first major step as a run starts), with block memory (e.g. a saturation's region) and the
/// status of enabled and triggered subsystems as they are there.
///
/// The matrices are composed from local Jacobians, in one pass over the execution order: each
/// signal element gets a sparse row of derivatives with respect to z = [x; xd; du]; an output
/// adds its block's local derivatives times the rows of its inputs, and its own states'; a
/// block that does not run at the point (in a subsystem that is disabled there) holds its
/// outputs (zero rows). ẋ and the new discrete states are composed the same way. A block's
/// local Jacobian is the one it declares (Block::output_jacobian, derivative_jacobian,
/// discrete_jacobian); otherwise central differences of that one result, perturbing one of
/// its inputs or own states v at a time with the step h = cbrt(eps) max(|v|, 1), taken at h,
/// h / 2 and h / 4; the value is the Richardson extrapolation R(h) = (4 D(h/2) - D(h)) / 3, and
/// error_estimate the largest |R(h) - R(h/2)| over every numerically differentiated local
/// entry (0 when every block on the way declares its Jacobian): an estimate of the error of
/// R(h), whose leading truncation term is 16 times R(h/2)'s.
///
/// Discrete models: a diagram with discrete states or sample times gives the discrete model of
/// one period H (LinearizeRequest::sample_time; default the smallest period of the diagram),
/// as dlinmod does: the state is [x; xd] at the sample instants, the inputs are held over the
/// period (zero-order hold), the discrete outputs are held from the instant they are computed,
/// and the continuous part is discretised exactly with the matrix exponential of the block
/// matrix [[A, B], [0, 0]] H. Every discrete block must run every H (one rate); the discrete
/// states are as the run leaves them at `at` (after the update of a hit at `at`). A continuous
/// diagram with sample_time > 0 gives its zero-order-hold discretisation.

#include <Eigen/Core>
#include <Eigen/SparseCore>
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
  /// Period H of a discrete model; 0: the diagram's smallest period when it has discrete
  /// states or sample times, else a continuous model.
  double sample_time = 0.0;
  /// kCompose: local Jacobians composed over the execution order (sparse, linear in the size
  /// of the diagram). kDense: central differences of the whole diagram's ẋ and y, one state or
  /// input at a time (2 x 2 (n + inputs) evaluations of every block; continuous models only),
  /// kept to compare with.
  enum class Method { kCompose, kDense };
  Method method = Method::kCompose;
};

struct LinearModel {
  /// Column major; x' = A x + B u (continuous) or x[k+1] = A x[k] + B u[k] (discrete),
  /// y = C x + D u. Entries that are exactly zero are not stored.
  Eigen::SparseMatrix<double> A, B, C, D;
  std::vector<std::string> state_names, input_names, output_names;
  double t = 0.0;
  /// the operating point's state (state_names' order: the continuous states, then in a
  /// discrete model the discrete states, "blk.name" or "blk.name[k]" as the continuous ones)
  Eigen::VectorXd x;
  double sample_time = 0.0;  ///< 0: a continuous model
  double error_estimate = 0.0;
  /// e.g. an input that reaches no state and no output (its columns of B and D are zero), a
  /// block that is not differentiable at the operating point
  std::vector<std::string> warnings;
};

/// The model as JSON: A, B, C, D (lists of rows), states, inputs, outputs (names), t,
/// sample_time, error_estimate; numbers read back to the same doubles (a non-finite one is
/// null). A matrix with no rows is [].
std::string linear_model_json(const LinearModel& m);

/// Throws DiagramError for an address that is not a signal (naming the option and the
/// address), a time outside [0, t_end], a sample time that is not a positive number or that a
/// discrete block does not run at, a dense request for a discrete model, and when the run to
/// `at` fails (with its SimulationError's text); SimulationError when an evaluation at the
/// operating point fails.
LinearModel linearize(std::shared_ptr<const CompiledDiagram> diagram, const RunSettings& settings,
                      const LinearizeRequest& request);

}  // namespace engine

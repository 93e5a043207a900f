#pragma once
/// trim(): an operating point of a compiled diagram, with SUNDIALS KINSOL.
///
/// Unknowns: the continuous and discrete states that are not fixed (--fix-state), and the
/// values of the input points that are not fixed (--fix-input). An input point is a signal
/// address ("blk.port"); its value u is an additive offset on that signal, as linearize()'s
/// perturbation is: every block that reads the signal sees the block's own value plus u. So
/// u = 0 is the diagram as it runs, and `linearize --at op.json` adds the same u.
///
/// Equations, at t = 0 with block memory as the first major step leaves it:
///   ẋ = 0                  every continuous state
///   xd⁺ − xd = 0           every discrete state (a fixed point of the update at a hit of
///                          every rate)
///   y(ADDR) − V = 0        every --fix-output ADDR=V
/// The unknowns start at the diagram's initial values, the inputs at 0.
///
/// Solver: as many unknowns as equations, KINSOL's Newton iteration with a line search and a
/// dense linear solver, the Jacobian by central differences (step cbrt(eps) max(|v|, 1) per
/// unknown). Any other count (or a KINSOL stop short of the tolerance, e.g. at a singular
/// Jacobian): Gauss-Newton with minimum-norm steps (the pseudo-inverse of the same Jacobian,
/// a complete orthogonal decomposition) and a backtracking line search on the residual's
/// 2-norm: with more unknowns than equations it finds the solution nearest the start in the
/// Newton sense; with no solution, a local minimum of the residual, the closest point.
///
/// A block's state vector is its continuous states followed by its discrete states;
/// `ID[k]` is its k-th element (1-based).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/running/settings.h"

namespace engine {

/// A named vector: a block id and its state vector, or a signal address and its value.
using NamedValues = std::vector<std::pair<std::string, std::vector<double>>>;

struct OperatingPoint {
  NamedValues states;   ///< every block with states, in block order
  NamedValues inputs;   ///< input point address -> its value (the offset added to the signal)
  NamedValues outputs;  ///< --fix-output and --output addresses -> the signal's value
  double t = 0.0;
  double residual = 0.0;  ///< max-norm of the equations at the point
  bool converged = false;
  int iterations = 0;
  std::string method;  ///< "kinsol" or "gauss-newton"
  std::string source;  ///< the file it was read from ("" when found here), for messages
};

/// One --fix-state, --fix-input or --fix-output: its target and value (one number, broadcast
/// over the target's elements, or one per element). `option` is the text the user gave
/// ("--fix-state p[1]=0"), for messages.
struct TrimFix {
  std::string target;
  std::vector<double> values;
  std::string option;
};

struct TrimRequest {
  std::vector<std::string> inputs;   ///< input points: their values are unknowns
  std::vector<std::string> outputs;  ///< more signals to report in the op's "outputs"
  std::vector<TrimFix> fix_states;   ///< "ID" (the whole state vector) or "ID[k]"
  std::vector<TrimFix> fix_inputs;   ///< an address among `inputs`
  std::vector<TrimFix> fix_outputs;  ///< a signal address
  double tolerance = 1e-9;           ///< largest |equation| accepted
  int max_iterations = 200;
};

struct TrimResult {
  OperatingPoint op;
  /// Not converged: the largest residuals, largest first, each "what = value" (e.g.
  /// "d/dt p.theta.x[1] = 0.5"), at most 10.
  std::vector<std::string> worst;
  std::vector<std::string> warnings;
};

/// The value text of a fix: an expression or bracket literal as in a diagram ("0", "pi/4",
/// "[0, 1]"). Throws std::invalid_argument naming `option` and the text.
std::vector<double> parse_trim_value(const std::string& option, const std::string& text);

/// Throws DiagramError (naming the option) for a --fix-state that names no block, a block
/// without states or a k out of range, a --fix-input not among the inputs, an address that is
/// not a signal, a value of the wrong length; SimulationError when an evaluation fails.
/// A point that does not meet the tolerance is returned with converged = false.
TrimResult trim(std::shared_ptr<const CompiledDiagram> diagram, const RunSettings& settings,
                const TrimRequest& request);

/// DIR/<run name>.op.json's text: states, inputs, outputs, residual, t, converged,
/// iterations, method (numbers read back to the same doubles; a vector of one is a number in
/// inputs and outputs, a list in states).
std::string operating_point_json(const OperatingPoint& op);

/// The continuous and discrete initial states the op gives (Simulation::set_initial_state):
/// every block with states must be in op.states with its state vector's length, and every
/// id there must be such a block. Throws DiagramError naming `source` (the op's file) and the
/// key.
std::pair<Eigen::VectorXd, Eigen::VectorXd> initial_state_of(const CompiledDiagram& cd,
                                                             const OperatingPoint& op,
                                                             const std::string& source);

}  // namespace engine

#pragma once
/// Solver interface: integrates an ODE system handed over as callbacks.
///
/// `solvers/` knows nothing of blocks or diagrams. The engine builds an `OdeSystem` from a
/// compiled diagram and drives a `Solver` one step at a time: it sets a stop time (the next
/// discrete sample hit or the end time), asks for one step, reads dense output at the output
/// times inside that step, handles events at the step end and re-initialises when it changed
/// the state or a discontinuous input.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace solvers {

/// Fixed-step stepping (rk4, euler, and the stateless stepper's max_step grid): a remaining
/// distance to the stop time within this fraction of the step counts as a full step, so stop
/// times on the grid are hit exactly despite rounding of k h.
inline constexpr double kLandingFraction = 1e-9;

/// Return codes of the callbacks, CVODE's convention: 0 success, > 0 recoverable (the solver
/// retries with a smaller step), < 0 unrecoverable (the solver stops and reports the failure).
constexpr int kCallbackOk = 0;
constexpr int kCallbackRecoverable = 1;
constexpr int kCallbackFatal = -1;

/// An ODE system x' = f(t, x) with root functions g(t, x).
/// Callbacks may throw; a solver catches the exception inside its own frames, stops, and
/// rethrows it to the caller of `step()` (exceptions never cross C frames).
struct OdeSystem {
  int num_states = 0;
  int num_roots = 0;
  /// f(t, x, xdot): writes num_states derivatives. Returns a kCallback* code.
  std::function<int(double t, const double* x, double* xdot)> rhs;
  /// g(t, x, g): writes num_roots values whose sign changes are events. May be empty if num_roots == 0.
  std::function<int(double t, const double* x, double* g)> roots;
  /// Structural sparsity of the Jacobian df/dx in compressed-column form: the rows that may be
  /// non-zero in column j are jac_rows[jac_colptr[j] .. jac_colptr[j + 1]). A superset of the
  /// numeric non-zeros (it may hold zeros, never miss a non-zero); the diagonal need not be in
  /// it. Empty: unknown, every entry may be non-zero (the sparse linear solvers then refuse).
  std::vector<int> jac_colptr, jac_rows;
};

/// Settings common to all solvers. Nothing has a silent default: the engine fills every field
/// from the diagram or the command line, and records them in the run metadata.
struct SolverSettings {
  std::string method = "cvode-bdf";  ///< cvode-bdf | cvode-adams | rk4 | euler
  double rtol = 0.0;                 ///< relative tolerance (variable-step solvers)
  double atol = 0.0;                 ///< absolute tolerance (variable-step solvers)
  double max_step = 0.0;             ///< largest step; 0 means unlimited (recorded as such)
  double fixed_step = 0.0;           ///< step of the fixed-step solvers (rk4, euler)
  long max_num_steps = 100000000;    ///< hard limit on internal steps over the whole run
  /// What CVODE does at a discontinuity (see CvodeSolver): "always" re-initialises with a new
  /// Jacobian (the historic behaviour); "reuse" re-initialises keeping the Jacobian and, after
  /// a change of held inputs, the first step learnt at the previous one; "auto"
  /// continues without re-initialising when the change is small against the error control,
  /// else as "reuse", and falls back to a re-initialisation when the step after it fails.
  std::string restart = "always";
  /// Linear solver of CVODE's Newton iteration: "dense", "klu" (sparse LU), "band", or "auto"
  /// (dense below CvodeSolver::kSparseCrossover = 20 states, measured, or without a sparsity
  /// pattern, else band when the pattern's bandwidth is small, else klu).
  std::string linear_solver = "dense";
};

/// Names accepted by SolverSettings::restart and ::linear_solver, for messages and `--help`.
std::vector<std::string> restart_policy_names();
std::vector<std::string> linear_solver_names();

/// Run statistics, cumulative over initialize/reinitialize.
struct SolverStats {
  long steps = 0;                  ///< internal steps taken
  long rhs_evals = 0;              ///< right-hand-side evaluations (incl. finite-difference Jacobians)
  long jac_evals = 0;              ///< Jacobian evaluations
  long error_test_failures = 0;    ///< local error test failures
  long nonlinear_iterations = 0;   ///< Newton / functional iterations
  long nonlinear_conv_failures = 0;///< nonlinear solver convergence failures
  long root_evals = 0;             ///< root function evaluations
  long reinits = 0;                ///< number of reinitializations
  long continued = 0;              ///< discontinuities passed without a restart (restart = auto)
  long fallbacks = 0;              ///< of those, steps redone after a restart because they failed
  long jac_reuses = 0;             ///< Jacobians kept across a reinitialization
  int last_order = 0;              ///< method order used on the last step
  double last_step = 0.0;          ///< size of the last step
};

/// A failure inside the solver: flag name (e.g. "CV_CONV_FAILURE"), numeric flag, time reached.
class SolverError : public std::runtime_error {
 public:
  SolverError(std::string flag_name, int flag, double t, const std::string& message)
      : std::runtime_error(message), flag_name_(std::move(flag_name)), flag_(flag), t_(t) {}
  const std::string& flag_name() const { return flag_name_; }
  int flag() const { return flag_; }
  double t() const { return t_; }

 private:
  std::string flag_name_;
  int flag_;
  double t_;
};

/// What one call to `step()` did.
struct StepResult {
  double t = 0.0;            ///< time reached; never beyond the stop time
  bool reached_stop = false; ///< t equals the stop time exactly
  bool root_found = false;   ///< one or more root functions changed sign in this step
};

/// One-step integrator. Usage: initialize(); then repeatedly step(t_stop), interpolate() for
/// output times inside the step, and reinitialize() after a discontinuity.
class Solver {
 public:
  virtual ~Solver() = default;

  /// Set up for `system` (kept by reference: it must outlive the solver) at (t0, x0).
  virtual void initialize(const OdeSystem& system, double t0, std::span<const double> x0) = 0;
  /// Restart at (t, x) after a discontinuity (state reset, discrete update, mode change).
  virtual void reinitialize(double t, std::span<const double> x) = 0;
  /// After a discontinuity of f at the current time that left the state unchanged (a held
  /// discrete input changed, nothing else): a solver may continue without a restart when the
  /// change is small (CvodeSolver with restart = "auto"); by default it restarts.
  virtual void input_changed(double t, std::span<const double> x) { reinitialize(t, x); }
  /// Take one internal step, never passing t_stop (> current time). Throws SolverError.
  virtual StepResult step(double t_stop) = 0;
  /// Current time and state (after the last step).
  virtual double time() const = 0;
  virtual std::span<const double> state() const = 0;
  /// Dense output: the state at t inside the last step [t_prev, t_now]. Throws if outside.
  virtual void interpolate(double t, std::span<double> x) = 0;
  /// After a step with root_found: per root function, +1 rising, -1 falling, 0 none.
  virtual std::span<const int> roots_fired() const = 0;
  /// Estimated local error of the last step per state (for failure attribution); may be zeros.
  virtual void local_error_weights(std::span<double> err) const { for (auto& e : err) e = 0.0; }
  virtual SolverStats stats() const = 0;
  virtual std::string name() const = 0;
  /// True for variable-step solvers that honour rtol/atol.
  virtual bool adaptive() const = 0;
};

/// The one table of solver methods: every name the engine, the CLI and the metadata accept,
/// what kind of method it is (which settings it needs) and a one-line description. Code
/// outside solvers/ asks this table instead of matching method names itself.
struct SolverInfo {
  enum class Kind { kAdaptive, kFixedStep };
  const char* name;         ///< as written in solver="..." and --solver
  Kind kind;                ///< kAdaptive: needs rtol and atol (max_step optional);
                            ///< kFixedStep: needs step
  const char* description;  ///< one line, for documentation and messages
  bool adaptive() const { return kind == Kind::kAdaptive; }
  bool fixed_step() const { return kind == Kind::kFixedStep; }
};

/// Every method, in the order messages list them.
std::span<const SolverInfo> solver_table();

/// The table entry of `method`, nullptr when unknown.
const SolverInfo* find_solver(std::string_view method);

/// Factory: a method of solver_table(). Throws std::invalid_argument naming the known
/// methods, or when a required setting (tolerances, fixed step) is missing.
std::unique_ptr<Solver> make_solver(const SolverSettings& settings);

/// Names accepted by make_solver, for messages and `--help` (the names of solver_table()).
std::vector<std::string> solver_names();

}  // namespace solvers

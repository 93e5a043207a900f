#pragma once
/// CVODE (SUNDIALS 6) behind the `Solver` interface: variable-step, variable-order BDF
/// ("cvode-bdf", stiff) or Adams-Moulton ("cvode-adams", non-stiff), both with a Newton
/// nonlinear solver and the SUNDIALS dense direct linear solver. Driven in one-step mode with a
/// stop time per step.
///
/// Jacobian: a dense forward-difference approximation supplied through CVodeSetJacFn
/// (`jac_trampoline`), the same algorithm as CVODE's internal cvLsDenseDQJac (which mallocs per
/// call): column j is (f(t, y + inc_j e_j) - f(t, y)) / inc_j with
/// inc_j = max(sqrt(uround) |y_j|, r0 / ewt_j), r0 = 1000 |h| uround N ||f(t, y)||_wrms(ewt)
/// (r0 = 1 if that norm is 0), uround = DBL_EPSILON, ewt CVODE's error weights and h the step
/// being attempted. The arithmetic is operation for operation that of cvLsDenseDQJac, so the
/// run is bit for bit the same as with CVODE's own finite differences (checked on Robertson's
/// problem and x'' = -x, BDF and Adams: same states, steps and counters). Its N rhs calls count in
/// stats().rhs_evals; an exception or error code from rhs inside it stops the step as anywhere
/// else (a recoverable code makes CVODE retry with a smaller step).
///
/// Failures: every SUNDIALS call is checked and a negative flag becomes a `SolverError` with the
/// CVODE flag name, the flag and the time reached. Exceptions thrown by the callbacks are caught
/// in the C trampolines (they never cross CVODE's frames), CVODE is told to stop (-1) and the
/// exception is rethrown from `step()`; it takes priority over CVODE's own flag.
///
/// Limits: the whole-run step limit settings.max_num_steps is enforced in `step()` (CVODE's own
/// mxstep counts per CVode() call, which in one-step mode is one step); the smallest step is set
/// to 10 ulps of the current time, so a step that cannot succeed fails with CV_ERR_FAILURE,
/// CV_CONV_FAILURE or CV_REPTD_RHSFUNC_ERR instead of creeping on with steps below roundoff.
///
/// Allocation: this class allocates nothing in `step()`, `interpolate()` or the trampolines
/// (all vectors are created in `initialize()`), and neither does CVODE on any step but the first
/// after `initialize()`: there the first CVode() call runs CVODE's initial setup, whose linear
/// solver interface (cvLsInitialize) clones the Jacobian matrix for its saved copy (savedJ):
/// 5 blocks in SUNDIALS 6.4.1 (matrix, ops, content and column pointers by malloc, data by
/// calloc). CVodeSetLinearSolver does not allocate it; cvLsInitialize runs again on the first
/// step after CVodeReInit but keeps the existing copy, so neither `reinitialize()` nor the step
/// after it allocates. Error paths allocate (the message of a SolverError). Measured with a
/// malloc interposition in tests/solvers/solver_test.cpp.

#include <exception>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "solvers/solver.h"

namespace solvers {

/// CVODE BDF or Adams with Newton iteration and a dense finite-difference Jacobian.
class CvodeSolver final : public Solver {
 public:
  /// Linear multistep family.
  enum class Method { kBdf, kAdams };

  /// Checks the settings: rtol > 0, atol > 0, max_step >= 0 (0 = unlimited),
  /// max_num_steps > 0; throws std::invalid_argument otherwise.
  CvodeSolver(Method method, const SolverSettings& settings);
  ~CvodeSolver() override;
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  void initialize(const OdeSystem& system, double t0, std::span<const double> x0) override;
  void reinitialize(double t, std::span<const double> x) override;
  StepResult step(double t_stop) override;
  double time() const override { return t_; }
  std::span<const double> state() const override;
  void interpolate(double t, std::span<double> x) override;
  std::span<const int> roots_fired() const override { return roots_fired_; }
  /// |estimated local error| * error weight per state, from the last step.
  void local_error_weights(std::span<double> err) const override;
  SolverStats stats() const override;
  std::string name() const override;
  bool adaptive() const override { return true; }

 private:
  /// Which SUNDIALS module a flag comes from (the flag names differ).
  enum class FlagKind { kCvode, kLinearSolver };

  struct ContextDeleter {
    void operator()(SUNContext ctx) const;
  };
  struct VectorDeleter {
    void operator()(N_Vector v) const;
  };
  struct MatrixDeleter {
    void operator()(SUNMatrix m) const;
  };
  struct LinearSolverDeleter {
    void operator()(SUNLinearSolver ls) const;
  };
  struct CvodeDeleter {
    void operator()(void* mem) const;
  };
  using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
  using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
  using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
  using LinearSolverPtr =
      std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
  using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

  static int rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data);
  static int root_trampoline(double t, N_Vector y, double* gout, void* user_data);
  /// CVLsJacFn: the dense finite-difference Jacobian of rhs at (t, y), fy = rhs(t, y), into
  /// `jac`. Returns 0, or the first non-zero code of rhs (exceptions stored as in rhs).
  static int jac_trampoline(double t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                            N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);

  /// Throws SolverError when flag < 0: "<call> failed at t = ... s: <FLAG_NAME> (<flag>)".
  void check(int flag, const char* call, FlagKind kind = FlagKind::kCvode) const;
  /// Rethrows (and clears) an exception stored by a trampoline.
  void rethrow_pending();
  /// Adds CVODE's counters since the last (re)initialization to `base_`.
  void accumulate_counters();
  /// Reads CVODE's counters since the last (re)initialization (zeros if it never stepped).
  SolverStats live_counters() const;

  Method method_;
  SolverSettings settings_;
  const OdeSystem* system_ = nullptr;
  double t_ = 0.0;
  // True once CVode() ran since the last (re)initialization. CVodeReInit resets the integrator
  // counters at once but the linear solver's counters only at the next CVode() call, so the
  // live counters are only meaningful (and only accumulated) when this is set.
  bool live_ = false;
  bool ready_ = false;  // initialize() completed
  SolverStats base_;    // counters accumulated over previous (re)initializations
  std::exception_ptr pending_;
  // rhs calls made by jac_trampoline since the last (re)initialization.
  long jac_rhs_evals_ = 0;
  std::vector<int> roots_fired_;

  // Declaration order = reverse destruction order: CVODE memory goes first, context last.
  ContextPtr ctx_;
  VectorPtr y_;    // state at t_
  VectorPtr dky_;  // interpolation target
  VectorPtr ele_;  // estimated local errors
  VectorPtr ewt_;  // error weights
  // Work vectors of jac_trampoline: perturbed state, rhs at it, CVODE's current error weights.
  VectorPtr jac_y_;
  VectorPtr jac_f_;
  VectorPtr jac_ewt_;
  MatrixPtr jac_;
  LinearSolverPtr ls_;
  CvodePtr mem_;
};

}  // namespace solvers

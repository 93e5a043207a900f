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
/// Linear solvers (settings.linear_solver): "dense" as above; "klu" (SUNDIALS's KLU sparse LU,
/// compressed-column matrix) and "band" (SUNDIALS's banded LU, half-bandwidths from the pattern)
/// need OdeSystem's structural pattern. Their finite-difference Jacobian is coloured: columns
/// that share no row (greedy distance-2 colouring of the column intersection graph, columns in
/// order, smallest free colour) are perturbed together, one rhs call per colour, each with the
/// increment inc_j above; entry (i, j) of the pattern is (f_i(y + sum_c inc_k e_k) - f_i(y)) /
/// inc_j, exact in exact arithmetic because no other column of the colour touches row i. The
/// diagonal is always in the matrix pattern (CVODE forms I - gamma J in place). "auto" picks
/// dense below kSparseCrossover states or without a pattern, else band when the band holds at
/// most kBandFill times the pattern's entries, else klu. KLU's symbolic analysis is done once
/// per initialize() and kept across CVodeReInit (its initialize op is replaced by one that
/// keeps a valid factorisation's ordering), so re-initialisations allocate nothing.
///
/// Discontinuities (settings.restart): "always": reinitialize() is CVodeReInit with a new
/// Jacobian at the first step (the historic behaviour). "reuse": CVodeReInit, but the first
/// Jacobian request after it is answered with the last Jacobian computed when that one is at
/// most kMaxJacAgeSteps steps old (CVODE's own msbj); CVODE asks again, and gets a fresh one,
/// when Newton fails to converge with it. "auto": as "reuse" for reinitialize(); input_changed()
/// continues without any restart when d = |h| ||f_new - y'||_wrms <= kContinueThreshold, where
/// h is the next step CVODE will try, y' the derivative of CVODE's interpolant at t (f before
/// the change), f_new = rhs(t, x) after it (one rhs call) and the norm CVODE's weighted RMS
/// norm with its error weights: h f_new - h y' is the change the discontinuity makes to the
/// first step's increment, in units of the local error test. The step after a continuation is
/// checked: when it fails an error test, has a nonlinear convergence failure, returns an error
/// flag or finds a root, it is discarded and redone after a reinitialization at the point of
/// the discontinuity (a fall-back, counted in stats().fallbacks).
/// Initial step after an input_changed() reinitialization ("reuse" and "auto"): CVODE's own
/// estimate (cvHin, 2-4 rhs calls) only the first time; afterwards the step CVODE planned
/// after the first step of the previous such reinitialization (an order-1 step that passed its
/// error test, or the one it shrank to), passed with CVodeSetInitStep. Samples of one diagram
/// see similar dynamics, so it rarely fails (it then shrinks as usual). A first step cut short
/// by the stop time teaches nothing, and reinitialize() (a state reset, a memory change, a
/// root) lets CVODE estimate the step and teaches nothing either. The step is never grown:
/// growing it by 1.5 per sample cost accuracy on the chapter-7 experiments (bench/README.md).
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
/// Allocation (dense, band and klu alike): this class allocates nothing in `step()`, `interpolate()` or the trampolines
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

/// CVODE BDF or Adams with Newton iteration and a dense, band or sparse finite-difference
/// Jacobian.
class CvodeSolver final : public Solver {
 public:
  /// Linear multistep family.
  enum class Method { kBdf, kAdams };
  /// Linear solver of the Newton iteration (after resolving "auto").
  enum class LinearSolver { kDense, kKlu, kBand };
  /// Discontinuity policy, SolverSettings::restart.
  enum class Restart { kAlways, kReuse, kAuto };

  /// "auto" uses a sparse solver from this many states on: measured with `bench_jacobian
  /// --crossover` (bench/README.md), whole runs of a lag chain and of a ring, dense
  /// against band and KLU: from 20 states the better sparse one costs >= 15 % less CPU on
  /// both, at 10-15 states the three are within 10 % (dense ahead on the ring).
  static constexpr int kSparseCrossover = 20;
  /// "auto" prefers band while (mu + ml + 1) * n <= kBandFill * pattern entries.
  static constexpr double kBandFill = 4.0;
  /// A kept Jacobian is reused after CVodeReInit while at most this many steps old.
  static constexpr long kMaxJacAgeSteps = 50;
  /// input_changed() continues without a restart while |h| ||f_new - y'||_wrms is at most this.
  static constexpr double kContinueThreshold = 0.1;

  /// Checks the settings: rtol > 0, atol > 0, max_step >= 0 (0 = unlimited),
  /// max_num_steps > 0; throws std::invalid_argument otherwise.
  CvodeSolver(Method method, const SolverSettings& settings);
  ~CvodeSolver() override;
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  void initialize(const OdeSystem& system, double t0, std::span<const double> x0) override;
  void reinitialize(double t, std::span<const double> x) override;
  void input_changed(double t, std::span<const double> x) override;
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
  /// The linear solver in use (after initialize()).
  LinearSolver linear_solver() const { return lin_; }
  /// Number of colours of the coloured finite-difference Jacobian (= rhs calls per Jacobian);
  /// the number of states for the dense one.
  int jacobian_colours() const { return num_colours_; }
  /// For tests: the finite-difference Jacobian at (t, x) as the linear solver would receive it
  /// now (CVODE's current error weights and step: call after a step), dense column-major n x n,
  /// zeros outside the pattern. Allocates; does not change the run.
  std::vector<double> jacobian(double t, std::span<const double> x);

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

  /// Dense forward differences, column by column (cvLsDenseDQJac).
  int dense_jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix jac);
  /// Coloured forward differences into the sparse or band matrix.
  int coloured_jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix jac);
  /// Pattern (with diagonal), colouring and band widths from system_; picks lin_.
  void setup_pattern();
  /// reinitialize(); `soft`: only held inputs changed (input_changed()).
  void reinit_from(double t, std::span<const double> x, bool soft);
  /// CVodeReInit at (t, y_) with the Jacobian kept per the policy; `soft` starts at the learnt
  /// step (reuse, auto), else CVODE estimates it.
  void reinit_at(double t, bool soft);
  /// Total steps so far (over reinitializations).
  long total_steps() const;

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
  // Jacobian requests answered from saved_jac_ since the last (re)initialization.
  long jac_reuses_live_ = 0;
  std::vector<int> roots_fired_;

  LinearSolver lin_ = LinearSolver::kDense;
  Restart restart_ = Restart::kAlways;
  // Matrix pattern (CSC, diagonal included, rows sorted), colouring (columns grouped by colour,
  // CSR-like), half-bandwidths of the band solver.
  std::vector<sunindextype> pat_colptr_, pat_rows_;
  std::vector<int> colour_ptr_, colour_cols_;
  int num_colours_ = 0;
  sunindextype mu_ = 0, ml_ = 0;
  std::vector<double> inc_;  // per-column increment of the coloured Jacobian
  // Jacobian kept for reuse: valid, computed at total step jac_step_; answer the next request
  // from it (set by reinit_at under reuse/auto).
  bool saved_valid_ = false;
  bool reuse_next_ = false;
  long jac_step_ = 0;
  // A continuation (restart = auto) is pending: the next step is checked; if it fails, CVODE
  // restarts at (cont_t_, cont_y_).
  bool cont_pending_ = false;
  double cont_t_ = 0.0;
  // First step after a reinitialization (restart = reuse or auto): the step CVODE planned
  // after the first step of the previous reinitialization (0: CVODE estimates it, as on the
  // first one); learn_h0_ asks step() to record it after the next successful step.
  double next_h0_ = 0.0;
  bool learn_h0_ = false;

  // Declaration order = reverse destruction order: CVODE memory goes first, context last.
  ContextPtr ctx_;
  VectorPtr y_;    // state at t_
  VectorPtr dky_;  // interpolation target
  /// interpolate() at t == t_, and its errors (out of line: the row path stays small).
  [[gnu::noinline, gnu::cold]] void interpolate_rest(double t, std::span<double> x);
  double* y_data_ = nullptr;    // N_VGetArrayPointer(y_), set with it (serial: stable)
  double* dky_data_ = nullptr;  // N_VGetArrayPointer(dky_)
  VectorPtr ele_;  // estimated local errors
  VectorPtr ewt_;  // error weights
  // Work vectors of jac_trampoline: perturbed state, rhs at it, CVODE's current error weights.
  VectorPtr jac_y_;
  VectorPtr jac_f_;
  VectorPtr jac_ewt_;
  VectorPtr cont_y_;  // state at a continuation; also f_new of input_changed()
  VectorPtr cont_f_;
  MatrixPtr jac_;
  MatrixPtr saved_jac_;
  LinearSolverPtr ls_;
  CvodePtr mem_;
};

}  // namespace solvers

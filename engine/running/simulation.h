#pragma once
/// Simulation: owns time, the state vectors and every signal value; drives a Solver.
///
/// Semantics (Simulink's; the full contract is docs/stepping.md): a major step happens at t0,
/// after every accepted solver step, at every located zero crossing and at every discrete
/// sample hit. Steps are bounded by max_step (CVODE) or are the fixed step (rk4, euler), with
/// or without continuous states; without continuous states, and under rk4/euler when the
/// diagram has zero-crossing functions, every output time is a step end too. At a major step
/// the engine
///   1. computes the outputs (continuous ones, and discrete ones whose rate hits now),
///   2. lets blocks update memory / reset states (update_major) until nothing changes; a
///      located crossing that this step's hits or memory changes undid is dropped first,
///   3. logs the row if t is an output time,
///   4. updates the discrete states of the rates that hit,
///   5. re-initialises the solver if a state was reset, memory changed or a held discrete
///      output changed (a discontinuity for the solver).
/// Between major steps the solver sees x' = f(t, x) with memory and discrete outputs frozen;
/// modes are never updated there. An output row that is not at a major step (CVODE with
/// states, whose located crossings keep every mode constant across a step; rk4/euler without
/// zero crossings) comes from the solver's own dense output. Sample hits and output times
/// are integer multiples of one base tick (an exact rational), so equal times compare equal
/// and no hit is lost to floating-point drift.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/running/row_writer.h"
#include "engine/running/settings.h"
#include "engine/running/time_grid.h"
#include "solvers/solver.h"

namespace engine {

struct RunStats {
  solvers::SolverStats solver;
  long major_steps = 0;
  long major_outputs_reused = 0;  ///< major steps that reused the root evaluation's outputs
  /// major steps that evaluated no outputs: nothing read them (no major-step block, hit,
  /// event, output row at that time, and not the last step)
  long major_outputs_skipped = 0;
  /// output rows between major steps that evaluated only what the logs need (ExecPlan::rows)
  long row_subset_evaluations = 0;
  long zero_crossing_events = 0;
  long discrete_hits = 0;
  long rhs_calls = 0;     ///< engine right-hand-side evaluations (all solvers)
  long output_rows = 0;
  double wall_seconds = 0.0;
};

struct RunResult {
  bool completed = false;
  double t_reached = 0.0;
  std::optional<SimulationError> error;  ///< set when !completed
  bool interrupted = false;               ///< stopped by request (e.g. Ctrl-C)
  std::string integrator;                 ///< the solver that ran (no states: "none ...")
  Log log;
  RunStats stats;
  RunSettings settings;
};

class Simulation {
 public:
  Simulation(std::shared_ptr<const CompiledDiagram> diagram, RunSettings settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Called now and then with the current time (for a progress bar).
  void set_progress(std::function<void(double t, double t_end)> callback);
  /// When set and true, the run stops at the next step and returns what it has.
  void set_stop_flag(const std::atomic<bool>* flag) { stop_flag_ = flag; }
  /// Send every output row to `sink` as it is produced (not owned; must outlive run()).
  void set_row_sink(RowSink* sink);
  /// Keep the rows in RunResult::log (default true). With false and a sink, memory no longer
  /// grows with the run's length; the log then holds the columns and the row count only.
  void set_keep_log(bool keep);

  /// The run's time grid (validated; throws DiagramError as plan_time_grid does) and its
  /// output columns: for size checks before run() (e.g. free disk space for a CSV).
  const TimeGrid& time_grid();
  std::vector<std::string> columns() const;

  /// Run from 0 to t_end. Solver and block failures do not throw: the result says
  /// completed = false and carries the error and every row computed before it. Throws
  /// DiagramError before anything runs when the time grid cannot be represented or a kept
  /// log could not fit in this machine's memory.
  RunResult run();

  /// x' = f(t, x) of the diagram with memory and discrete outputs as they are now (after a run,
  /// or, if it has not run, after the first major step at t = 0 as a run takes it: the rates
  /// that hit at 0 compute their outputs and update their states): for linearisation, custom solvers and
  /// benchmarks. Allocation-free after the first call. Throws SimulationError naming the
  /// block and state when a block's derivative is not finite or a block fails.
  void derivatives(double t, std::span<const double> x, std::span<double> xdot);

  /// An additive offset on one output signal, for perturbed evaluations (linearisation):
  /// `du` (the signal's size) is added to the output's value right after its block computes
  /// it, so every block that reads the signal sees the perturbed value.
  struct SignalOffset {
    int block = 0, output = 0;
    std::span<const double> du;
  };
  /// derivatives() with `offsets` applied, through a separate evaluation path (each output's
  /// own calc function, in execution order): runs never read the offsets. Afterwards
  /// signals() holds this evaluation's outputs (offsets included). Constant outputs keep
  /// their values across calls. Throws as derivatives() does.
  void derivatives_with_offsets(double t, std::span<const double> x,
                                std::span<const SignalOffset> offsets, std::span<double> xdot);
  /// The signal buffer as the last evaluation left it (CompiledDiagram's output offsets).
  std::span<const double> signals() const;
  /// The workspace the evaluations above use, as the last run or evaluation left it (signals,
  /// states, memory, which subsystems run): for analyses that evaluate one block at a time
  /// around that point (engine/analysis/linearize.cpp). A caller that changes a value there
  /// puts it back before the next evaluation.
  Workspace& workspace();

  // ---- operating points (engine/analysis/trim.h) ------------------------------------------
  /// Start from these states instead of the model's initial values: every later run (and the
  /// first standalone evaluation) sets them right after the workspace takes its initial
  /// values, before the first major step. `x0` has num_x values, `xd0` num_xd (an empty
  /// vector keeps that part's initial values).
  void set_initial_state(Eigen::VectorXd x0, Eigen::VectorXd xd0);
  /// One evaluation as at a sample hit of every rate at time t, from the states (x, xd), with
  /// `offsets` applied (as derivatives_with_offsets): every output (continuous and discrete)
  /// in execution order, ẋ into `xdot`, then every discrete block's update, the discrete
  /// states after it into `xd_next`. Memory stays as the last major step left it;
  /// signals() then holds this evaluation's outputs. Throws as derivatives() does.
  void sample_hit_with_offsets(double t, std::span<const double> x, std::span<const double> xd,
                               std::span<const SignalOffset> offsets, std::span<double> xdot,
                               std::span<double> xd_next);

  /// After run(): final continuous state, and a signal's final value by address.
  Eigen::VectorXd final_state() const;
  Eigen::VectorXd final_value(const std::string& address) const;
  const CompiledDiagram& diagram() const { return *cd_; }

 private:
  struct Impl;
  std::shared_ptr<const CompiledDiagram> cd_;
  std::unique_ptr<Impl> impl_;
  const std::atomic<bool>* stop_flag_ = nullptr;
};

}  // namespace engine

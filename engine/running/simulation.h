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
#include "solvers/solver.h"

namespace engine {

/// Fully resolved run settings (diagram attributes overridden by the command line).
struct RunSettings {
  double t_end = 0.0;        ///< s
  double output_step = 0.0;  ///< s
  solvers::SolverSettings solver;
  /// Run every output through its block's calc function instead of the execution plan's
  /// kernels (the same code: for tests and benchmarks of the plan).
  bool generic_calc = false;
  /// A major step without a hit or event at the point where the zero-crossing functions were
  /// just evaluated reuses those outputs instead of computing them again (false: always
  /// compute; for tests of the reuse).
  bool reuse_root_outputs = true;
  /// Where the settings were written (the <diagram> element), for time-grid and size errors;
  /// just the file when unknown.
  SourceLoc loc;
};

/// Merge the diagram's settings with overrides (CLI); throws DiagramError naming what is
/// missing or invalid ("no rtol given: set rtol=\"...\" on <diagram> or pass --rtol").
RunSettings resolve_settings(const SimSettings& diagram, const SimSettings& overrides,
                             const std::string& where);

/// Base tick of the sample-time grid: an exact rational num/den seconds.
struct Tick {
  long long num = 1, den = 1;
  /// Time of tick k as one correctly rounded division (identical for identical k). The run
  /// checks before it starts that k * num fits in 64 bits for every tick it will count
  /// (plan_time_grid); a k beyond that is a broken invariant, not a wrapped product.
  double time(long long k) const {
    long long kn = 0;
    ENGINE_DEMAND(!__builtin_mul_overflow(k, num, &kn));
    return static_cast<double>(kn) / static_cast<double>(den);
  }
};

/// Greatest common tick of the given positive durations (each approximated as a rational
/// with denominator <= 1e9, relative error <= 1e-12). Throws DiagramError if they are not
/// commensurate enough to count in 64-bit ticks. Every product is overflow-checked.
Tick common_tick(const std::vector<double>& durations, const std::string& where);

/// The integer time grid of a run: the base tick, the output step and every discrete rate in
/// ticks, the last output row. Built before anything runs.
struct TimeGrid {
  Tick tick;
  long long out_ticks = 0;    ///< output_step in ticks
  long long out_k_max = 0;    ///< index of the last output row (rows = out_k_max + 1)
  long long end_ticks = 0;    ///< ticks up to t_end (rounded up)
  std::vector<long long> rate_period, rate_offset;  ///< per rate of the diagram, in ticks
  long long rows() const { return out_k_max + 1; }
};

/// Time grid of `cd` run with `s`. Throws DiagramError (located at the settings) when the grid
/// cannot be represented: durations not commensurate, a common tick too fine, or t_end so far
/// away that its tick count overflows 64 bits (the message gives the largest t_end that fits).
TimeGrid plan_time_grid(const CompiledDiagram& cd, const RunSettings& s);

/// A sink's write failure (see RowSink).
class OutputWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Receives each output row (t first, then the logged columns) as the run produces it, e.g.
/// a CSV file streamed to disk (engine/output/output.h). Must not throw from the stepping loop except
/// for a real write failure (throw OutputWriteError: the run ends with completed = false and
/// that message, blaming no block).
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void write_row(std::span<const double> row) = 0;
};

/// Logged samples: column 0 is t, one row per output time.
///
/// By default a Simulation keeps every row in `data` (the library API: tests, examples,
/// analysis). A run that streams its rows to a RowSink may drop them from memory
/// (Simulation::set_keep_log(false), what `blocksim run` does): then `data` stays empty,
/// `rows_not_kept` counts the rows that went only to the sink, and rows() still counts all.
class Log {
 public:
  std::vector<std::string> columns;
  std::vector<double> data;        ///< row-major, the rows kept in memory
  long long rows_not_kept = 0;     ///< rows streamed to a sink and not kept in `data`
  long long rows() const {
    return (columns.empty() ? 0 : static_cast<long long>(data.size() / columns.size())) +
           rows_not_kept;
  }
  bool kept() const { return rows_not_kept == 0; }
  int cols() const { return static_cast<int>(columns.size()); }
  double at(long long row, int col) const {
    return data[static_cast<std::size_t>(row) * columns.size() + col];
  }
  /// Column index by name, -1 if absent.
  int find(const std::string& name) const;
  /// A whole column; throws std::out_of_range naming the known columns if absent.
  Eigen::VectorXd column(const std::string& name) const;
};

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
  /// or as initialised at t = 0 if it has not run): for linearisation, custom solvers and
  /// benchmarks. Allocation-free after the first call. Throws SimulationError naming the
  /// block and state when a block's derivative is not finite or a block fails.
  void derivatives(double t, std::span<const double> x, std::span<double> xdot);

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

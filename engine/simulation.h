#pragma once
/// Simulation: owns time, the state vectors and every signal value; drives a Solver.
///
/// Semantics (Simulink's): a major step happens at t0, after every accepted solver step, at
/// every located zero crossing and at every discrete sample hit. At a major step the engine
///   1. computes the outputs (continuous ones, and discrete ones whose rate hits now),
///   2. lets blocks update memory / reset states (update_major) until nothing changes,
///   3. logs the row if t is an output time,
///   4. updates the discrete states of the rates that hit,
///   5. re-initialises the solver if a state was reset, memory changed or a held discrete
///      output changed (a discontinuity for the solver).
/// Between major steps the solver sees x' = f(t, x) with memory and discrete outputs frozen.
/// Output rows at t_k = k * output_step come from the solver's own dense output. Sample hits
/// and output times are integer multiples of one base tick (an exact rational), so equal
/// times compare equal and no hit is lost to floating-point drift.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/compile.h"
#include "engine/errors.h"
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
};

/// Merge the diagram's settings with overrides (CLI); throws DiagramError naming what is
/// missing or invalid ("no rtol given: set rtol=\"...\" on <diagram> or pass --rtol").
RunSettings resolve_settings(const SimSettings& diagram, const SimSettings& overrides,
                             const std::string& where);

/// Base tick of the sample-time grid: an exact rational num/den seconds.
struct Tick {
  long long num = 1, den = 1;
  /// Time of tick k as one correctly rounded division (identical for identical k).
  double time(long long k) const {
    return static_cast<double>(k * num) / static_cast<double>(den);
  }
};

/// Greatest common tick of the given positive durations (each approximated as a rational
/// with denominator <= 1e9, relative error <= 1e-12). Throws DiagramError if they are not
/// commensurate enough to count in 64-bit ticks.
Tick common_tick(const std::vector<double>& durations, const std::string& where);

/// Logged samples: column 0 is t, one row per output time.
class Log {
 public:
  std::vector<std::string> columns;
  std::vector<double> data;  ///< row-major
  int rows() const { return columns.empty() ? 0 : static_cast<int>(data.size() / columns.size()); }
  int cols() const { return static_cast<int>(columns.size()); }
  double at(int row, int col) const { return data[static_cast<std::size_t>(row) * columns.size() + col]; }
  /// Column index by name, -1 if absent.
  int find(const std::string& name) const;
  /// A whole column; throws std::out_of_range naming the known columns if absent.
  Eigen::VectorXd column(const std::string& name) const;
};

struct RunStats {
  solvers::SolverStats solver;
  long major_steps = 0;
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

  /// Run from 0 to t_end. Solver and block failures do not throw: the result says
  /// completed = false and carries the error and every row computed before it.
  RunResult run();

  /// x' = f(t, x) of the diagram with memory and discrete outputs as they are now (after a run,
  /// or as initialised at t = 0 if it has not run): for linearisation, custom solvers and
  /// benchmarks. Allocation-free after the first call.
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

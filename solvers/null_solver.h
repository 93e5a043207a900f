#pragma once
/// Solver for systems without continuous states (purely discrete or algebraic diagrams).
///
/// There is nothing to integrate, so a step costs nothing but its major step; what bounds it
/// is what the blocks must see. A step ends at the stop time the engine sets (the next
/// discrete hit, output time or t_end) and is never longer than `max_step` (the diagram's
/// max_step under CVODE, the fixed step under rk4 and euler; 0: no limit). As in the
/// fixed-step solvers, step ends are computed as origin + k·max_step from the last stop time
/// or restart, so times do not drift, and a remainder within 1e-9·max_step of a full step
/// lands on the stop time.
///
/// Root functions can depend on t only; a sign change between the step's ends is located by
/// bisection on t to 1e-13 relative and reported there (the state is empty, so this is exact
/// up to the bisection tolerance). CVODE cannot be used here: it needs at least one state.

#include <span>
#include <string>
#include <vector>

#include "solvers/solver.h"

namespace solvers {

class NullSolver final : public Solver {
 public:
  /// max_step: the longest step (s), 0 for no limit; throws std::invalid_argument when
  /// negative or not finite. max_num_steps: the steps allowed over the whole run (as for the
  /// other solvers, SolverSettings::max_num_steps); one more throws SolverError
  /// "TOO_MUCH_WORK".
  explicit NullSolver(double max_step = 0.0, long max_num_steps = 100000000);

  void initialize(const OdeSystem& system, double t0, std::span<const double> x0) override;
  void reinitialize(double t, std::span<const double> x) override;
  StepResult step(double t_stop) override;
  double time() const override { return t_; }
  std::span<const double> state() const override { return {}; }
  void interpolate(double t, std::span<double> x) override;
  std::span<const int> roots_fired() const override { return fired_; }
  SolverStats stats() const override { return stats_; }
  std::string name() const override { return "none (no continuous states)"; }
  bool adaptive() const override { return false; }

 private:
  void eval_roots(double t, std::vector<double>& g);

  const OdeSystem* system_ = nullptr;
  double h_ = 0.0;            // longest step, 0: none
  long max_num_steps_;
  double t_ = 0.0, t_prev_ = 0.0;
  double t_origin_ = 0.0;     // step ends are t_origin_ + k_ * h_
  long k_ = 0;
  std::vector<double> g_lo_, g_hi_, g_mid_;
  std::vector<int> fired_;
  SolverStats stats_;
};

}  // namespace solvers

#pragma once
/// Solver for systems without continuous states (purely discrete or algebraic diagrams).
///
/// There is nothing to integrate: a step goes straight to the stop time. Root functions can
/// then depend on t only; a sign change between the step's ends is located by bisection on t
/// to 1e-13 relative and reported there (the state is empty, so this is exact up to the
/// bisection tolerance). CVODE cannot be used here: it needs at least one state.

#include <span>
#include <string>
#include <vector>

#include "solvers/solver.h"

namespace solvers {

class NullSolver final : public Solver {
 public:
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
  double t_ = 0.0, t_prev_ = 0.0;
  std::vector<double> g_lo_, g_hi_, g_mid_;
  std::vector<int> fired_;
  SolverStats stats_;
};

}  // namespace solvers

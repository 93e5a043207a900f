#pragma once
/// Fixed-step explicit solvers behind the `Solver` interface: classic 4th-order Runge-Kutta
/// ("rk4", Simulink ode4) and forward Euler ("euler", Simulink ode1).
///
/// Steps have size h = settings.fixed_step; a step is shortened to land exactly on the stop
/// time, and a remaining distance within 1e-9·h of h counts as one full step (so stop times on
/// the grid are hit exactly despite rounding). Step ends are computed as origin + k·h, where the
/// origin is the last (re)initialization or stop time reached, so times do not drift.
///
/// Roots: g is evaluated at every step end and compared with its value at the previous step
/// end. A sign change, or reaching exactly zero from non-zero, fires the root (+1 rising,
/// -1 falling). Limitation: the crossing is not located inside the step (the event is reported
/// at the step end, up to h late), and a double crossing within one step goes unnoticed.
///
/// Dense output is the cubic Hermite interpolant between the last two step ends using x and f
/// at both; it is exact at the ends. f at the new end is computed lazily, once per step, and is
/// reused as the first stage of the next step (no extra rhs evaluation).
///
/// Callbacks run in C++ frames only, so their exceptions propagate unchanged; a non-zero
/// return code becomes a SolverError "RHS_FAILURE" / "ROOT_FAILURE" (a fixed-step solver cannot
/// retry with a smaller step, so recoverable codes fail too). On any failure the state stays at
/// the last step end. `step()` and `interpolate()` allocate no heap memory.

#include <span>
#include <string>
#include <vector>

#include "solvers/solver.h"

namespace solvers {

/// Fixed-step RK4 (ode4) or forward Euler (ode1).
class FixedStepSolver final : public Solver {
 public:
  /// Integration formula.
  enum class Method { kRk4, kEuler };

  /// Checks the settings: fixed_step > 0 and finite, max_num_steps > 0; throws
  /// std::invalid_argument otherwise. rtol, atol and max_step are not used.
  FixedStepSolver(Method method, const SolverSettings& settings);

  void initialize(const OdeSystem& system, double t0, std::span<const double> x0) override;
  void reinitialize(double t, std::span<const double> x) override;
  StepResult step(double t_stop) override;
  double time() const override { return t_; }
  std::span<const double> state() const override { return x_; }
  void interpolate(double t, std::span<double> x) override;
  std::span<const int> roots_fired() const override { return roots_fired_; }
  SolverStats stats() const override { return stats_; }
  std::string name() const override;
  bool adaptive() const override { return false; }

 private:
  /// f(t, x) into xdot; counts the call; throws SolverError on a non-zero return code.
  void eval_rhs(double t, const double* x, double* xdot);
  /// g(t, x) into g; counts the call; throws SolverError on a non-zero return code.
  void eval_roots(double t, const double* x, double* g);
  /// Restart bookkeeping at (t, x) shared by initialize and reinitialize.
  void restart(double t, std::span<const double> x);

  Method method_;
  double h_;
  long max_num_steps_;
  const OdeSystem* system_ = nullptr;

  double t_ = 0.0;         // current time (end of the last step)
  double t_prev_ = 0.0;    // start of the last step
  double h_last_ = 0.0;    // size of the last step since the last restart (0: none yet)
  double t_origin_ = 0.0;  // step ends are t_origin_ + k_ * h_
  long k_ = 0;
  bool f_now_valid_ = false;  // f_now_ holds f(t_, x_)

  std::vector<double> x_, x_prev_, x_new_;      // states at t_, t_prev_, and scratch
  std::vector<double> f_now_, f_prev_;          // f at t_ (lazy) and at t_prev_
  std::vector<double> k2_, k3_, k4_, x_stage_;  // RK4 stages
  std::vector<double> g_prev_, g_now_;          // root functions at the last two step ends
  std::vector<int> roots_fired_;
  SolverStats stats_;
};

}  // namespace solvers

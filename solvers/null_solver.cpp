#include "solvers/null_solver.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace solvers {

NullSolver::NullSolver(double max_step, long max_num_steps)
    : h_(max_step), max_num_steps_(max_num_steps) {
  if (!(h_ >= 0.0) || !std::isfinite(h_))
    throw std::invalid_argument("NullSolver: max_step must be >= 0 and finite, got " +
                                std::to_string(h_));
  if (max_num_steps_ <= 0)
    throw std::invalid_argument("NullSolver: max_num_steps must be > 0, got " +
                                std::to_string(max_num_steps_));
}

void NullSolver::initialize(const OdeSystem& system, double t0, std::span<const double> x0) {
  if (system.num_states != 0 || !x0.empty())
    throw std::invalid_argument("NullSolver: the system has continuous states");
  system_ = &system;
  t_ = t_prev_ = t_origin_ = t0;
  k_ = 0;
  g_lo_.assign(system.num_roots, 0.0);
  g_hi_.assign(system.num_roots, 0.0);
  g_mid_.assign(system.num_roots, 0.0);
  fired_.assign(system.num_roots, 0);
  stats_ = {};
  if (system.num_roots > 0) eval_roots(t_, g_lo_);
}

void NullSolver::reinitialize(double t, std::span<const double>) {
  t_ = t_prev_ = t_origin_ = t;
  k_ = 0;
  ++stats_.reinits;
  if (system_->num_roots > 0) eval_roots(t_, g_lo_);
}

void NullSolver::eval_roots(double t, std::vector<double>& g) {
  ++stats_.root_evals;
  const int rc = system_->roots(t, nullptr, g.data());
  if (rc != kCallbackOk) throw SolverError("ROOT_FAILURE", rc, t, "root function failed");
}

StepResult NullSolver::step(double t_stop) {
  if (!(t_stop > t_)) throw std::invalid_argument("NullSolver: stop time not after current time");
  if (stats_.steps >= max_num_steps_) {
    char t[32];
    const auto end = std::to_chars(t, t + sizeof t, t_).ptr;  // shortest round-trip form
    throw SolverError("TOO_MUCH_WORK", 0, t_,
                      "no continuous states: failed at t = " + std::string(t, end) +
                          " s: TOO_MUCH_WORK: max_num_steps = " + std::to_string(max_num_steps_) +
                          " steps taken");
  }
  StepResult r;
  ++stats_.steps;
  t_prev_ = t_;
  // The step's end: the stop time, or the next point of the max_step grid before it.
  double end = t_stop;
  bool land = true;
  if (h_ > 0.0) {
    const double next = t_origin_ + static_cast<double>(k_ + 1) * h_;
    if (next < t_stop - kLandingFraction * h_) {
      end = next;
      land = false;
    }
  }
  double hi = end;
  bool crossed = false;
  if (system_->num_roots > 0) {
    eval_roots(hi, g_hi_);
    auto changed = [&](const std::vector<double>& a, const std::vector<double>& b) {
      for (std::size_t i = 0; i < a.size(); ++i)
        if ((a[i] < 0 && b[i] >= 0) || (a[i] > 0 && b[i] <= 0)) return true;
      return false;
    };
    if (changed(g_lo_, g_hi_)) {
      crossed = true;
      double lo = t_;
      while (hi - lo > 1e-13 * std::max(1.0, std::abs(hi))) {
        const double mid = 0.5 * (lo + hi);
        eval_roots(mid, g_mid_);
        if (changed(g_lo_, g_mid_)) {
          hi = mid;
          g_hi_ = g_mid_;
        } else {
          lo = mid;
        }
      }
      for (std::size_t i = 0; i < fired_.size(); ++i) {
        const double a = g_lo_[i], b = g_hi_[i];
        fired_[i] = (a < 0 && b >= 0) ? 1 : ((a > 0 && b <= 0) ? -1 : 0);
      }
    }
    g_lo_ = g_hi_;
  }
  t_ = hi;
  if (crossed || land) {  // the engine restarts the solver after an event; a stop is an origin
    t_origin_ = t_;
    k_ = 0;
  } else {
    ++k_;
  }
  r.t = t_;
  r.reached_stop = !crossed && t_ == t_stop;
  r.root_found = crossed;
  stats_.last_step = t_ - t_prev_;
  return r;
}

void NullSolver::interpolate(double t, std::span<double>) {
  if (t < t_prev_ || t > t_)
    throw SolverError("BAD_T", -1, t_, "interpolation outside the last step");
}

}  // namespace solvers

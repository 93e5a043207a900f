#include "solvers/rk4_solver.h"
#include "solvers/system_check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace solvers {
namespace {

// Shortest decimal form that reads back to the same double.
std::string format_seconds(double t) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), t);
  return std::string(buf, res.ptr);
}

}  // namespace

FixedStepSolver::FixedStepSolver(Method method, const SolverSettings& settings)
    : method_(method), h_(settings.fixed_step), max_num_steps_(settings.max_num_steps) {
  if (!(h_ > 0.0) || !std::isfinite(h_)) {
    throw std::invalid_argument("solver '" + name() + "': fixed_step must be > 0 and finite, got " +
                                format_seconds(h_));
  }
  if (max_num_steps_ <= 0) {
    throw std::invalid_argument("solver '" + name() + "': max_num_steps must be > 0, got " +
                                std::to_string(max_num_steps_));
  }
}

std::string FixedStepSolver::name() const {
  return method_ == Method::kRk4 ? "rk4" : "euler";
}

void FixedStepSolver::eval_rhs(double t, const double* x, double* xdot) {
  ++stats_.rhs_evals;
  const int rc = system_->rhs(t, x, xdot);
  if (rc != kCallbackOk) {
    throw SolverError("RHS_FAILURE", rc, t_,
                      name() + " failed at t = " + format_seconds(t_) + " s: RHS_FAILURE (" +
                          std::to_string(rc) + "): rhs returned " + std::to_string(rc) +
                          " at t = " + format_seconds(t) + " s");
  }
}

void FixedStepSolver::eval_roots(double t, const double* x, double* g) {
  ++stats_.root_evals;
  const int rc = system_->roots(t, x, g);
  if (rc != kCallbackOk) {
    throw SolverError("ROOT_FAILURE", rc, t_,
                      name() + " failed at t = " + format_seconds(t_) + " s: ROOT_FAILURE (" +
                          std::to_string(rc) + "): root function returned " + std::to_string(rc) +
                          " at t = " + format_seconds(t) + " s");
  }
}

void FixedStepSolver::initialize(const OdeSystem& system, double t0, std::span<const double> x0) {
  check_system(name(), system, x0, /*needs_a_state=*/false);
  system_ = &system;
  const auto n = static_cast<std::size_t>(system.num_states);
  const auto m = static_cast<std::size_t>(system.num_roots);
  for (auto* v : {&x_, &x_prev_, &x_new_, &f_now_, &f_prev_, &k2_, &k3_, &k4_, &x_stage_}) {
    v->assign(n, 0.0);
  }
  g_prev_.assign(m, 0.0);
  g_now_.assign(m, 0.0);
  roots_fired_.assign(m, 0);
  stats_ = SolverStats{};
  restart(t0, x0);
}

void FixedStepSolver::reinitialize(double t, std::span<const double> x) {
  if (system_ == nullptr) {
    throw std::logic_error("solver '" + name() + "': reinitialize() before initialize()");
  }
  if (x.size() != x_.size()) {
    throw std::invalid_argument("solver '" + name() + "': reinitialize: x has size " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(x_.size()));
  }
  restart(t, x);
  ++stats_.reinits;
}

void FixedStepSolver::restart(double t, std::span<const double> x) {
  std::copy(x.begin(), x.end(), x_.begin());
  std::copy(x.begin(), x.end(), x_prev_.begin());
  t_ = t;
  t_prev_ = t;
  h_last_ = 0.0;
  t_origin_ = t;
  k_ = 0;
  f_now_valid_ = false;
  std::fill(roots_fired_.begin(), roots_fired_.end(), 0);
  if (!g_prev_.empty())
    eval_roots(t_, x_.data(), g_prev_.data());
}

StepResult FixedStepSolver::step(double t_stop) {
  if (system_ == nullptr)
    throw std::logic_error("solver '" + name() + "': step() before initialize()");
  if (!(t_stop > t_)) {
    throw std::invalid_argument("solver '" + name() + "': step: stop time " +
                                format_seconds(t_stop) + " s is not after the current time " +
                                format_seconds(t_) + " s");
  }
  if (stats_.steps >= max_num_steps_) {
    throw SolverError("TOO_MUCH_WORK", 0, t_,
                      name() + " failed at t = " + format_seconds(t_) +
                          " s: TOO_MUCH_WORK: max_num_steps = " + std::to_string(max_num_steps_) +
                          " steps taken");
  }
  std::fill(roots_fired_.begin(), roots_fired_.end(), 0);

  double t_next = t_origin_ + static_cast<double>(k_ + 1) * h_;
  const bool land = t_next >= t_stop - kLandingFraction * h_;
  if (land)
    t_next = t_stop;
  const double dt = t_next - t_;
  const std::size_t n = x_.size();

  // Stage 1 is f at the current point; interpolate() may already have computed it.
  if (!f_now_valid_) {
    eval_rhs(t_, x_.data(), f_now_.data());
    f_now_valid_ = true;
  }
  const std::vector<double>& k1 = f_now_;
  if (method_ == Method::kEuler) {
    for (std::size_t i = 0; i < n; ++i) x_new_[i] = x_[i] + dt * k1[i];  // ode1
  } else {
    // Classic RK4 (ode4): stages at t, t + dt/2, t + dt/2, t + dt.
    const double half = 0.5 * dt;
    for (std::size_t i = 0; i < n; ++i) x_stage_[i] = x_[i] + half * k1[i];
    eval_rhs(t_ + half, x_stage_.data(), k2_.data());
    for (std::size_t i = 0; i < n; ++i) x_stage_[i] = x_[i] + half * k2_[i];
    eval_rhs(t_ + half, x_stage_.data(), k3_.data());
    for (std::size_t i = 0; i < n; ++i) x_stage_[i] = x_[i] + dt * k3_[i];
    eval_rhs(t_next, x_stage_.data(), k4_.data());
    for (std::size_t i = 0; i < n; ++i) {
      x_new_[i] = x_[i] + dt / 6.0 * (k1[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    }
  }
  if (!g_now_.empty())
    eval_roots(t_next, x_new_.data(), g_now_.data());

  // Commit (nothing above changed the state; swaps do not allocate).
  std::swap(x_prev_, x_);
  std::swap(x_, x_new_);
  std::swap(f_prev_, f_now_);
  f_now_valid_ = false;
  t_prev_ = t_;
  t_ = t_next;
  h_last_ = dt;
  if (land) {
    t_origin_ = t_stop;
    k_ = 0;
  } else {
    ++k_;
  }
  ++stats_.steps;
  stats_.last_order = method_ == Method::kRk4 ? 4 : 1;
  stats_.last_step = dt;

  StepResult result;
  for (std::size_t i = 0; i < g_now_.size(); ++i) {
    const double a = g_prev_[i];
    const double b = g_now_[i];
    if ((a < 0.0 && b > 0.0) || (a < 0.0 && b == 0.0)) {
      roots_fired_[i] = 1;
    } else if ((a > 0.0 && b < 0.0) || (a > 0.0 && b == 0.0)) {
      roots_fired_[i] = -1;
    }
    if (roots_fired_[i] != 0)
      result.root_found = true;
  }
  std::swap(g_prev_, g_now_);
  result.t = t_;
  result.reached_stop = t_ == t_stop;
  return result;
}

void FixedStepSolver::interpolate(double t, std::span<double> x) {
  if (system_ == nullptr) {
    throw std::logic_error("solver '" + name() + "': interpolate() before initialize()");
  }
  if (x.size() != x_.size()) {
    throw std::invalid_argument("solver '" + name() + "': interpolate: x has size " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(x_.size()));
  }
  const double fuzz =
      100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t_) + std::abs(h_last_));
  if (t < t_prev_ - fuzz || t > t_ + fuzz) {
    throw SolverError("BAD_T", 0, t_,
                      name() + ": interpolate: t = " + format_seconds(t) +
                          " s is outside the last step [" + format_seconds(t_prev_) + ", " +
                          format_seconds(t_) + "] s: BAD_T");
  }
  if (t == t_ || h_last_ == 0.0) {
    std::copy(x_.begin(), x_.end(), x.begin());
    return;
  }
  if (t == t_prev_) {
    std::copy(x_prev_.begin(), x_prev_.end(), x.begin());
    return;
  }
  if (!f_now_valid_) {
    eval_rhs(t_, x_.data(), f_now_.data());
    f_now_valid_ = true;
  }
  // Cubic Hermite on [t_prev_, t_] with theta in [0, 1].
  const double h = h_last_;
  const double s = std::clamp((t - t_prev_) / h, 0.0, 1.0);
  const double s2 = s * s;
  const double r = 1.0 - s;
  const double r2 = r * r;
  const double h00 = (1.0 + 2.0 * s) * r2;
  const double h10 = s * r2;
  const double h01 = s2 * (3.0 - 2.0 * s);
  const double h11 = s2 * (s - 1.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = h00 * x_prev_[i] + h10 * h * f_prev_[i] + h01 * x_[i] + h11 * h * f_now_[i];
  }
}

}  // namespace solvers

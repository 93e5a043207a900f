// Tests of the solvers/ layer: CVODE (BDF, Adams) and the fixed-step RK4 / Euler solvers,
// against closed-form solutions of x' = -x and x'' = -x.

#include "solvers/solver.h"
#include "solvers/system_check.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>

// Counts global operator new calls so the tests can check that our per-step code does not
// allocate. CVODE's own C allocations are counted separately by the malloc interposition below.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counts the C heap allocations (malloc, calloc, realloc) of the whole process, SUNDIALS'
// included, while g_count_mallocs is set. Link-time interposition: a malloc defined in the
// executable takes precedence over libc's for every shared library too; each function forwards
// to glibc's own allocator (__libc_*), so memory from any entry point can be released by any
// other, and behaviour is unchanged when counting is off. free is defined as well, as glibc
// requires of a malloc replacement. Not built under sanitizers, which replace malloc themselves;
// under valgrind, whose own malloc then serves the shared libraries, SUNDIALS' calls bypass it.
// In both cases the test that needs it says so and checks nothing.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define BLOCKSIM_NO_MALLOC_COUNT 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(__GLIBC__)
#define BLOCKSIM_NO_MALLOC_COUNT 1
#endif

namespace {
std::atomic<bool> g_count_mallocs{false};
std::atomic<long> g_mallocs{0};
[[maybe_unused]] void note_malloc() {
  if (g_count_mallocs.load(std::memory_order_relaxed))
    g_mallocs.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifndef BLOCKSIM_NO_MALLOC_COUNT
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  note_malloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  note_malloc();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  note_malloc();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept {
  __libc_free(p);
}
}  // extern "C"
#endif

// noipa (noinline, noclone): an inlined delete, or a clone specialised for a constant size
// ("operator delete(void*, unsigned long) [clone .constprop.0]"), would call free() from a
// function valgrind does not recognise as operator delete, which it reports as a mismatch with
// the operator new it intercepts.
[[gnu::noipa]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size))
    return p;
  throw std::bad_alloc();
}
[[gnu::noipa]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noipa]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

using solvers::OdeSystem;
using solvers::Solver;
using solvers::SolverError;
using solvers::SolverSettings;

// x' = -x, optionally with the root function g = x - 0.5 (crossed falling at t = ln 2).
OdeSystem decay_system(int num_roots = 0) {
  OdeSystem sys;
  sys.num_states = 1;
  sys.num_roots = num_roots;
  sys.rhs = [](double, const double* x, double* xdot) {
    xdot[0] = -x[0];
    return solvers::kCallbackOk;
  };
  sys.roots = [](double, const double* x, double* g) {
    g[0] = x[0] - 0.5;
    return solvers::kCallbackOk;
  };
  return sys;
}

// x'' = -x as x0' = x1, x1' = -x0.
OdeSystem oscillator_system() {
  OdeSystem sys;
  sys.num_states = 2;
  sys.rhs = [](double, const double* x, double* xdot) {
    xdot[0] = x[1];
    xdot[1] = -x[0];
    return solvers::kCallbackOk;
  };
  return sys;
}

// x'' = -x with the root function g = x0 (two crossings per period).
OdeSystem oscillator_with_root() {
  OdeSystem sys = oscillator_system();
  sys.num_roots = 1;
  sys.roots = [](double, const double* x, double* g) {
    g[0] = x[0];
    return solvers::kCallbackOk;
  };
  return sys;
}

// Robertson's stiff chemical kinetics (Hairer & Wanner II, IV.1): rate constants 0.04, 1e4, 3e7;
// from (1, 0, 0) the fast species y2 peaks at 3.65e-5 near t = 0.04, then everything relaxes
// over decades of t, so BDF takes growing steps with many Jacobian updates.
OdeSystem robertson_system() {
  OdeSystem sys;
  sys.num_states = 3;
  sys.rhs = [](double, const double* y, double* ydot) {
    const double r1 = 0.04 * y[0];
    const double r2 = 1e4 * y[1] * y[2];
    const double r3 = 3e7 * y[1] * y[1];
    ydot[0] = -r1 + r2;
    ydot[1] = r1 - r2 - r3;
    ydot[2] = r3;
    return solvers::kCallbackOk;
  };
  return sys;
}

// A stiff nonlinear chain with its structural pattern (f_i depends on x_{i-1} and x_i):
// x_0' = -x_0 + sin t, x_i' = k_i (x_{i-1} - x_i) - x_i^3 / 10, k_i from 1 to 1000.
OdeSystem chain_system(int n) {
  OdeSystem sys;
  sys.num_states = n;
  sys.rhs = [n](double t, const double* x, double* xdot) {
    xdot[0] = -x[0] + std::sin(t);
    for (int i = 1; i < n; ++i) {
      const double k = std::pow(1000.0, static_cast<double>(i) / (n - 1));
      xdot[i] = k * (x[i - 1] - x[i]) - x[i] * x[i] * x[i] / 10.0;
    }
    return solvers::kCallbackOk;
  };
  sys.jac_colptr.push_back(0);
  for (int j = 0; j < n; ++j) {
    sys.jac_rows.push_back(j);
    if (j + 1 < n)
      sys.jac_rows.push_back(j + 1);
    sys.jac_colptr.push_back(static_cast<int>(sys.jac_rows.size()));
  }
  return sys;
}

SolverSettings cvode_settings(const std::string& method, double rtol, double atol) {
  SolverSettings s;
  s.method = method;
  s.rtol = rtol;
  s.atol = atol;
  return s;
}

SolverSettings fixed_settings(const std::string& method, double h) {
  SolverSettings s;
  s.method = method;
  s.fixed_step = h;
  return s;
}

// Steps until t_end, returning the final state.
std::vector<double> run_to(Solver& solver, double t_end) {
  while (solver.time() < t_end) solver.step(t_end);
  const auto x = solver.state();
  return {x.begin(), x.end()};
}

// Final error of x' = -x, x(0) = 1 at t = 1 with a fixed-step method and step h.
double fixed_step_error(const std::string& method, double h) {
  const OdeSystem sys = decay_system();
  auto solver = solvers::make_solver(fixed_settings(method, h));
  const double x0[] = {1.0};
  solver->initialize(sys, 0.0, x0);
  return std::abs(run_to(*solver, 1.0)[0] - std::exp(-1.0));
}

// Least-squares slope of log(error) against log(h).
double convergence_slope(const std::string& method) {
  const std::vector<double> hs = {0.1, 0.05, 0.025, 0.0125};
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const double h : hs) {
    const double lx = std::log(h);
    const double ly = std::log(fixed_step_error(method, h));
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double n = static_cast<double>(hs.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

TEST_CASE("CVODE BDF and Adams: x' = -x matches exp(-t) at output points to 10 rtol + 10 atol") {
  // A run at (rtol, atol) controls the local error per step; the global error is the sum of the
  // local errors over the run (damped by the decay), so the solution is trusted to 10x the local
  // tolerance: |x - exp(-t)| <= 10 rtol |exp(-t)| + 10 atol (tests::solver_tol).
  // Measured worst |error| / allowed over t = 0.1 .. 5 (SUNDIALS 6.4.1): BDF 0.79 at
  // (1e-4, 1e-6); Adams 0.18 at (1e-4, 1e-6), 0.20 at (1e-8, 1e-10). BDF does NOT meet 10x at
  // every tolerance: 1.18 at (1e-6, 1e-9), 0.97 at (1e-8, 1e-10), 14 at (1e-10, 1e-12), because
  // the relative error grows as x decays to 7e-3 while BDF keeps low orders.
  struct Case {
    const char* method;
    double rtol, atol;
  };
  for (const Case c : {Case{"cvode-bdf", 1e-4, 1e-6}, Case{"cvode-adams", 1e-4, 1e-6},
                       Case{"cvode-adams", 1e-8, 1e-10}}) {
    const std::string method = c.method;
    const double rtol = c.rtol;
    const double atol = c.atol;
    CAPTURE(method);
    CAPTURE(rtol);
    const OdeSystem sys = decay_system();
    auto solver = solvers::make_solver(cvode_settings(method, rtol, atol));
    CHECK(solver->name() == method);
    CHECK(solver->adaptive());
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    int k = 1;  // output times t_k = 0.1 k, k = 1..50
    double worst_ratio = 0.0;
    double x[1];
    while (solver->time() < 5.0) {
      const auto r = solver->step(5.0);
      for (; k <= 50 && 0.1 * k <= r.t; ++k) {
        const double t = 0.1 * k;
        solver->interpolate(t, x);
        const double exact = std::exp(-t);
        const double allowed = 10 * rtol * exact + 10 * atol;
        worst_ratio = std::max(worst_ratio, std::abs(x[0] - exact) / allowed);
        CAPTURE(t);
        CHECK(std::abs(x[0] - exact) <= allowed);
      }
    }
    CHECK(k == 51);
    INFO(method << " rtol " << rtol << ": worst |error| / allowed = " << worst_ratio);
    CHECK(worst_ratio <= 1.0);
  }
}

TEST_CASE("CVODE: harmonic oscillator x'' = -x over 100 periods keeps phase and energy") {
  // rtol 1e-10, atol 1e-12 over 100 periods. The errors grow with the number of steps, each
  // adding a local error of ~rtol: BDF (larger error constants than Adams, and dissipative on
  // oscillations) takes ~25000 steps, Adams ~8800. Measured (SUNDIALS 6.4.1): BDF phase 5.4e-8 rad,
  // energy 2.0e-6; Adams phase 7.6e-9 rad, energy 1.0e-7, i.e. energy error ~ steps * rtol (BDF)
  // and below it (Adams). Bounds: phase 2e-7 (both), energy 1e-5 (BDF) and 1e-6 (Adams), 4-10x
  // above the measured values.
  const double t_end = 200.0 * std::numbers::pi;
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    const double energy_bound = method == "cvode-bdf" ? 1e-5 : 1e-6;
    const OdeSystem sys = oscillator_system();
    auto solver = solvers::make_solver(cvode_settings(method, 1e-10, 1e-12));
    const double x0[] = {1.0, 0.0};  // x = cos t, x' = -sin t
    solver->initialize(sys, 0.0, x0);
    const auto x = run_to(*solver, t_end);
    CHECK(solver->time() == t_end);
    const double phase_error = std::abs(std::atan2(-x[1], x[0]));  // exact phase is 0 mod 2 pi
    const double energy_error = std::abs(x[0] * x[0] + x[1] * x[1] - 1.0);
    INFO(method << ": phase error " << phase_error << " rad, energy error " << energy_error
                << ", steps " << solver->stats().steps);
    CHECK(phase_error < 2e-7);
    CHECK(energy_error < energy_bound);
  }
}

TEST_CASE("RK4 converges with order 4 and Euler with order 1 on x' = -x") {
  // Errors at t = 1 for h = 0.1 ... 0.0125 are far above roundoff (RK4: ~3e-7 ... 7e-11), so the
  // least-squares log-log slope is the method order up to higher-order terms.
  const double rk4 = convergence_slope("rk4");
  const double euler = convergence_slope("euler");
  INFO("slopes: rk4 " << rk4 << ", euler " << euler);
  CHECK(rk4 >= 3.8);
  CHECK(rk4 <= 4.2);
  CHECK(euler >= 0.9);
  CHECK(euler <= 1.1);
}

TEST_CASE("step() never passes the stop time and lands on it exactly") {
  // Stop times off and on the RK4 grid (h = 0.1, where 3 * 0.1 != 0.3 in floating point).
  const std::vector<double> stops = {0.3, 0.35, 0.7, 1.0, 1.0 + 1e-12, 1.25, 2.0};
  const std::vector<SolverSettings> all = {
      cvode_settings("cvode-bdf", 1e-6, 1e-9), cvode_settings("cvode-adams", 1e-6, 1e-9),
      fixed_settings("rk4", 0.1), fixed_settings("euler", 0.1)};
  for (const auto& settings : all) {
    CAPTURE(settings.method);
    const OdeSystem sys = decay_system();
    auto solver = solvers::make_solver(settings);
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    for (const double t_stop : stops) {
      CAPTURE(t_stop);
      for (int i = 0; i < 100000; ++i) {
        const double t_before = solver->time();
        const auto r = solver->step(t_stop);
        REQUIRE(r.t > t_before);
        REQUIRE(r.t <= t_stop);
        CHECK(r.t == solver->time());
        CHECK(r.reached_stop == (r.t == t_stop));
        if (r.reached_stop)
          break;
      }
      CHECK(solver->time() == t_stop);
    }
    // A stop time not after the current time is a caller error.
    CHECK_THROWS_AS(solver->step(solver->time()), std::invalid_argument);
  }
}

TEST_CASE("RK4: stops on the grid take full steps, off the grid a shortened last step") {
  const OdeSystem sys = decay_system();
  auto solver = solvers::make_solver(fixed_settings("rk4", 0.1));
  const double x0[] = {1.0};
  solver->initialize(sys, 0.0, x0);
  run_to(*solver, 1.0);  // 1.0 is 10 steps of 0.1, the last within 1e-9 h of h
  CHECK(solver->stats().steps == 10);
  run_to(*solver, 1.05);  // one shortened step
  CHECK(solver->stats().steps == 11);
  CHECK(solver->stats().last_step == doctest::Approx(0.05).epsilon(1e-12));
}

TEST_CASE("CVODE locates the root of g = x - 0.5 on x' = -x at ln 2, falling") {
  // CVODE brackets the root of the interpolated g to ~100 ulp of t; what remains is the
  // solution error at rtol 1e-10 (|dx| ~ 1e-10 over |x'| = 0.5 gives |dt| ~ 2e-10), so 1e-8
  // leaves a 50x margin.
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    const OdeSystem sys = decay_system(1);
    auto solver = solvers::make_solver(cvode_settings(method, 1e-10, 1e-12));
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    solvers::StepResult r;
    int roots = 0;
    double t_root = 0.0;
    while (solver->time() < 2.0) {
      r = solver->step(2.0);
      if (r.root_found) {
        ++roots;
        t_root = r.t;
        REQUIRE(solver->roots_fired().size() == 1);
        CHECK(solver->roots_fired()[0] == -1);
        CHECK(std::abs(solver->state()[0] - 0.5) < 1e-9);
      } else {
        CHECK(solver->roots_fired()[0] == 0);
      }
    }
    CHECK(roots == 1);
    CHECK(std::abs(t_root - std::log(2.0)) < 1e-8);
    CHECK(solver->stats().root_evals > 0);
  }
}

TEST_CASE("RK4 and Euler: a root fires at the first step end past the crossing") {
  // No location inside the step: the event is reported at the step end, at most h late.
  for (const std::string method : {"rk4", "euler"}) {
    CAPTURE(method);
    const OdeSystem sys = decay_system(1);
    auto solver = solvers::make_solver(fixed_settings(method, 0.01));
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    int roots = 0;
    double t_root = 0.0;
    while (solver->time() < 2.0) {
      const auto r = solver->step(2.0);
      if (r.root_found) {
        ++roots;
        t_root = r.t;
        CHECK(solver->roots_fired()[0] == -1);
      }
    }
    CHECK(roots == 1);
    // Euler's (1 - h)^n crosses 0.5 at n = 68.97, i.e. before ln 2 = 0.6931: it fires at 0.69.
    const double early = method == "euler" ? 0.005 : 1e-6;
    CHECK(t_root >= std::log(2.0) - early);
    CHECK(t_root <= std::log(2.0) + 0.01);
  }
}

TEST_CASE("An exception thrown by rhs inside CVODE is rethrown from step() unchanged") {
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    OdeSystem sys = decay_system();
    sys.rhs = [](double t, const double* x, double* xdot) {
      if (t > 1.0)
        throw std::logic_error("boom");
      xdot[0] = -x[0];
      return solvers::kCallbackOk;
    };
    auto solver = solvers::make_solver(cvode_settings(method, 1e-6, 1e-9));
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    CHECK_THROWS_WITH_AS(run_to(*solver, 5.0), "boom", std::logic_error);
    CHECK(solver->time() <= 1.0 + 1.0);
    // The solver stays usable: restart before the failure and step again.
    const double x1[] = {std::exp(-0.5)};
    solver->reinitialize(0.5, x1);
    CHECK(solver->step(0.9).t > 0.5);
  }
}

TEST_CASE("CVODE: rhs failing at any call, Jacobian's included, stops step() as it should") {
  // Every rhs call of the first steps fails in turn, once returning kCallbackFatal and once
  // throwing. A fatal code from a call made by the finite-difference Jacobian fails the linear
  // solver setup (CV_LSETUP_FAIL), one from any other call CV_RHSFUNC_FAIL (or
  // CV_FIRST_RHSFUNC_ERR for the very first call); so the calls failing with CV_LSETUP_FAIL are
  // the Jacobian's, 2 per Jacobian evaluation here, and the same calls must rethrow the exception.
  constexpr int kSteps = 5;
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    long calls = 0;
    long fail_at = 0;  // 1-based index of the failing call; 0: none
    bool throw_it = false;
    OdeSystem sys = oscillator_system();
    const auto plain_rhs = sys.rhs;
    sys.rhs = [&](double t, const double* x, double* xdot) {
      if (++calls == fail_at) {
        if (throw_it)
          throw std::runtime_error("boom " + std::to_string(calls));
        return solvers::kCallbackFatal;
      }
      return plain_rhs(t, x, xdot);
    };
    const double x0[] = {1.0, 0.0};
    auto solver = solvers::make_solver(cvode_settings(method, 1e-6, 1e-9));
    solver->initialize(sys, 0.0, x0);
    for (int i = 0; i < kSteps; ++i) solver->step(10.0);
    const long total = calls;
    const auto clean = solver->stats();
    CHECK(clean.rhs_evals == total);  // the Jacobian's calls included
    REQUIRE(clean.jac_evals >= 1);

    long jacobian_calls = 0;
    for (fail_at = 1; fail_at <= total; ++fail_at) {
      CAPTURE(fail_at);
      throw_it = false;
      calls = 0;
      solver->initialize(sys, 0.0, x0);
      std::string flag;
      try {
        for (int i = 0; i < kSteps; ++i) solver->step(10.0);
      } catch (const SolverError& e) {
        flag = e.flag_name();
      }
      if (flag == "CV_LSETUP_FAIL")
        ++jacobian_calls;
      else
        CHECK((flag == "CV_RHSFUNC_FAIL" || flag == "CV_FIRST_RHSFUNC_ERR"));

      throw_it = true;
      calls = 0;
      solver->initialize(sys, 0.0, x0);
      const std::string expected = "boom " + std::to_string(fail_at);
      CHECK_THROWS_WITH_AS(
          [&] {
            for (int i = 0; i < kSteps; ++i) solver->step(10.0);
          }(),
          expected.c_str(), std::runtime_error);
      // Usable again after a restart.
      solver->reinitialize(0.0, x0);
      CHECK(solver->step(10.0).t > 0.0);
    }
    CHECK(jacobian_calls == 2 * clean.jac_evals);
  }
}

TEST_CASE("An exception thrown by a root function inside CVODE is rethrown from step()") {
  OdeSystem sys = decay_system(1);
  sys.roots = [](double t, const double*, double* g) {
    if (t > 0.2)
      throw std::out_of_range("root boom");
    g[0] = 1.0;
    return solvers::kCallbackOk;
  };
  auto solver = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
  const double x0[] = {1.0};
  solver->initialize(sys, 0.0, x0);
  CHECK_THROWS_WITH_AS(run_to(*solver, 1.0), "root boom", std::out_of_range);
}

TEST_CASE("CVODE: a rhs producing NaN fails with a CVODE flag and the time reached") {
  OdeSystem sys = decay_system();
  sys.rhs = [](double t, const double* x, double* xdot) {
    xdot[0] = t > 1.0 ? std::numeric_limits<double>::quiet_NaN() : -x[0];
    return solvers::kCallbackOk;
  };
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    auto solver = solvers::make_solver(cvode_settings(method, 1e-6, 1e-9));
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    bool thrown = false;
    try {
      run_to(*solver, 5.0);
    } catch (const SolverError& e) {
      thrown = true;
      INFO(method << ": " << std::string(e.what()));
      CHECK(e.flag_name().rfind("CV_", 0) == 0);
      CHECK(e.flag() < 0);
      CHECK(e.t() == solver->time());  // the last step end CVODE reached
      CHECK(e.t() <= 1.0);
      CHECK(e.t() > 0.5);
      CHECK(std::string(e.what()).find("CVode failed at t = ") == 0);
      CHECK(std::string(e.what()).find(e.flag_name()) != std::string::npos);
    }
    CHECK(thrown);
  }
}

TEST_CASE("CVODE: a rhs that stays recoverable-failing fails instead of stalling") {
  // +1 asks CVODE to retry with a smaller step; past t = 1 no step succeeds. With no minimum
  // step CVODE would creep towards t = 1 with steps below roundoff forever (one-step mode).
  OdeSystem sys = decay_system();
  sys.rhs = [](double t, const double* x, double* xdot) {
    xdot[0] = -x[0];
    return t > 1.0 ? solvers::kCallbackRecoverable : solvers::kCallbackOk;
  };
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    auto solver = solvers::make_solver(cvode_settings(method, 1e-6, 1e-9));
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    try {
      run_to(*solver, 5.0);
      FAIL("no SolverError");
    } catch (const SolverError& e) {
      INFO(method << ": " << std::string(e.what()));
      CHECK(e.flag_name().rfind("CV_", 0) == 0);
      CHECK(e.t() <= 1.0);
      CHECK(e.t() > 0.99);
    }
    CHECK(solver->stats().steps < 10000);
  }
}

TEST_CASE("CVODE: a rhs returning an unrecoverable code fails with CV_RHSFUNC_FAIL") {
  OdeSystem sys = decay_system();
  sys.rhs = [](double t, const double* x, double* xdot) {
    xdot[0] = -x[0];
    return t > 1.0 ? solvers::kCallbackFatal : solvers::kCallbackOk;
  };
  auto solver = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
  const double x0[] = {1.0};
  solver->initialize(sys, 0.0, x0);
  try {
    run_to(*solver, 5.0);
    FAIL("no SolverError");
  } catch (const SolverError& e) {
    CHECK(e.flag_name() == "CV_RHSFUNC_FAIL");
    CHECK(e.t() <= 1.0);
  }
}

TEST_CASE("RK4: a callback returning non-zero fails with RHS_FAILURE / ROOT_FAILURE") {
  const double x0[] = {1.0};
  {
    OdeSystem sys = decay_system();
    sys.rhs = [](double t, const double* x, double* xdot) {
      xdot[0] = -x[0];
      return t > 0.5 ? solvers::kCallbackRecoverable : solvers::kCallbackOk;
    };
    auto solver = solvers::make_solver(fixed_settings("rk4", 0.1));
    solver->initialize(sys, 0.0, x0);
    try {
      run_to(*solver, 1.0);
      FAIL("no SolverError");
    } catch (const SolverError& e) {
      CHECK(e.flag_name() == "RHS_FAILURE");
      CHECK(e.flag() == solvers::kCallbackRecoverable);
      CHECK(e.t() == solver->time());  // the state stays at the last step end
      CHECK(e.t() <= 0.5);
    }
  }
  {
    OdeSystem sys = decay_system(1);
    sys.roots = [](double t, const double*, double* g) {
      g[0] = 1.0;
      return t > 0.5 ? solvers::kCallbackFatal : solvers::kCallbackOk;
    };
    auto solver = solvers::make_solver(fixed_settings("euler", 0.1));
    solver->initialize(sys, 0.0, x0);
    CHECK_THROWS_WITH_AS(run_to(*solver, 1.0), doctest::Contains("ROOT_FAILURE"), SolverError);
  }
  {
    OdeSystem sys = decay_system();
    sys.rhs = [](double, const double*, double*) -> int { throw std::runtime_error("rk4 boom"); };
    auto solver = solvers::make_solver(fixed_settings("rk4", 0.1));
    solver->initialize(sys, 0.0, x0);
    CHECK_THROWS_WITH_AS(solver->step(1.0), "rk4 boom", std::runtime_error);
  }
}

TEST_CASE("make_solver: missing settings and unknown methods are rejected") {
  CHECK_THROWS_WITH_AS(solvers::make_solver(cvode_settings("cvode-bdf", 0.0, 1e-9)),
                       doctest::Contains("rtol"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::make_solver(cvode_settings("cvode-adams", 1e-6, 0.0)),
                       doctest::Contains("atol"), std::invalid_argument);
  CHECK_THROWS_AS(solvers::make_solver(cvode_settings("cvode-bdf", -1e-6, 1e-9)),
                  std::invalid_argument);
  CHECK_THROWS_AS(solvers::make_solver(cvode_settings("cvode-bdf", std::nan(""), 1e-9)),
                  std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::make_solver(fixed_settings("rk4", 0.0)),
                       doctest::Contains("fixed_step"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::make_solver(fixed_settings("euler", -0.1)),
                       doctest::Contains("fixed_step"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::make_solver(fixed_settings("ode45", 0.1)),
                       doctest::Contains("cvode-bdf"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::make_solver(fixed_settings("ode45", 0.1)),
                       doctest::Contains("'ode45'"), std::invalid_argument);
  CHECK(solvers::solver_names() ==
        std::vector<std::string>{"cvode-bdf", "cvode-adams", "rk4", "euler"});
  // The fixed-step solvers need no tolerances, the variable-step ones no fixed step.
  CHECK_NOTHROW(solvers::make_solver(fixed_settings("rk4", 0.1)));
  CHECK_NOTHROW(solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9)));
}

TEST_CASE("initialize rejects a state vector of the wrong size") {
  const OdeSystem sys = decay_system();
  const double x0[] = {1.0, 2.0};
  auto cvode = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
  CHECK_THROWS_AS(cvode->initialize(sys, 0.0, x0), std::invalid_argument);
  auto rk4 = solvers::make_solver(fixed_settings("rk4", 0.1));
  CHECK_THROWS_AS(rk4->initialize(sys, 0.0, x0), std::invalid_argument);
}

TEST_CASE("initialize: CVODE and the fixed-step solvers check the system with check_system") {
  // One check for every solver (solvers/system_check.h): each initialize() gives the message
  // check_system gives for the same system, so no solver keeps a copy of its own.
  const double one[] = {1.0};
  auto expect_same = [&](solvers::Solver& solver, const OdeSystem& sys,
                         std::span<const double> x0, bool needs_a_state) {
    std::string direct, via;
    try {
      solvers::check_system(solver.name(), sys, x0, needs_a_state);
    } catch (const std::invalid_argument& e) {
      direct = e.what();
    }
    try {
      solver.initialize(sys, 0.0, x0);
    } catch (const std::invalid_argument& e) {
      via = e.what();
    }
    CHECK(!direct.empty());
    CHECK(via == direct);
  };
  auto cvode = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
  auto rk4 = solvers::make_solver(fixed_settings("rk4", 0.1));
  OdeSystem no_rhs = decay_system();
  no_rhs.rhs = nullptr;
  OdeSystem no_roots = decay_system(1);
  no_roots.roots = nullptr;
  OdeSystem negative = decay_system();
  negative.num_roots = -1;
  for (solvers::Solver* s : {cvode.get(), rk4.get()}) {
    const bool needs = s == cvode.get();
    expect_same(*s, no_rhs, one, needs);
    expect_same(*s, no_roots, one, needs);
    expect_same(*s, negative, one, needs);
  }
  OdeSystem none = decay_system();
  none.num_states = 0;
  expect_same(*cvode, none, {}, true);  // CVODE needs a state; RK4 takes a system without one
  CHECK_NOTHROW(solvers::check_system("rk4", none, {}, false));
  CHECK_THROWS_WITH_AS(solvers::check_system("cvode-bdf", none, {}, true),
                       "solver 'cvode-bdf': needs at least one state, got num_states = 0",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::check_system("rk4", negative, one, false),
                       "solver 'rk4': num_states and num_roots must be >= 0, got 1 and -1",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::check_system("rk4", no_rhs, one, false),
                       "solver 'rk4': OdeSystem::rhs is empty", std::invalid_argument);
  CHECK_THROWS_WITH_AS(solvers::check_system("euler", no_roots, one, false),
                       "solver 'euler': OdeSystem::roots is empty but num_roots = 1",
                       std::invalid_argument);
  const double two[] = {1.0, 2.0};
  CHECK_THROWS_WITH_AS(solvers::check_system("cvode-adams", decay_system(), two, true),
                       "solver 'cvode-adams': x0 has size 2, expected num_states = 1",
                       std::invalid_argument);
}

TEST_CASE("CVODE stats are positive and cumulative across reinitialize") {
  // The run 0 -> 1 is deterministic, so running it again after reinitialize(0, x0) must
  // exactly double every counter; this fails if CVodeReInit's counter reset were not
  // accumulated, or if the linear solver's (reset only at the next CVode call) were counted
  // twice.
  for (const std::string method : {"cvode-bdf", "cvode-adams"}) {
    CAPTURE(method);
    const OdeSystem sys = decay_system(1);
    auto solver = solvers::make_solver(cvode_settings(method, 1e-6, 1e-9));
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    run_to(*solver, 1.0);
    const auto a = solver->stats();
    CHECK(a.steps > 0);
    CHECK(a.rhs_evals > a.steps);
    CHECK(a.jac_evals > 0);
    CHECK(a.nonlinear_iterations >= a.steps);
    CHECK(a.root_evals > 0);
    CHECK(a.last_order >= 1);
    CHECK(a.last_step > 0.0);
    CHECK(a.reinits == 0);

    solver->reinitialize(0.0, x0);
    const auto between = solver->stats();  // before any step: unchanged except reinits
    CHECK(between.steps == a.steps);
    CHECK(between.rhs_evals == a.rhs_evals);
    CHECK(between.jac_evals == a.jac_evals);
    CHECK(between.reinits == 1);
    solver->reinitialize(0.0, x0);  // twice in a row must not count anything twice
    run_to(*solver, 1.0);
    const auto b = solver->stats();
    CHECK(b.steps == 2 * a.steps);
    CHECK(b.rhs_evals == 2 * a.rhs_evals);
    CHECK(b.jac_evals == 2 * a.jac_evals);
    CHECK(b.error_test_failures == 2 * a.error_test_failures);
    CHECK(b.nonlinear_iterations == 2 * a.nonlinear_iterations);
    CHECK(b.nonlinear_conv_failures == 2 * a.nonlinear_conv_failures);
    CHECK(b.root_evals == 2 * a.root_evals);
    CHECK(b.reinits == 2);
  }
}

TEST_CASE("Fixed-step stats: 4 rhs evaluations per RK4 step even with dense output") {
  // f at the new step end, computed for interpolation, is reused as the next step's stage 1.
  for (const std::string method : {"rk4", "euler"}) {
    CAPTURE(method);
    const OdeSystem sys = decay_system(1);
    auto solver = solvers::make_solver(fixed_settings(method, 0.1));
    CHECK_FALSE(solver->adaptive());
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    double x[1];
    while (solver->time() < 1.0) {
      const auto r = solver->step(1.0);
      solver->interpolate(r.t - 0.05, x);
    }
    solver->reinitialize(1.0, x0);
    run_to(*solver, 2.0);
    const auto s = solver->stats();
    const long per_step = method == "rk4" ? 4 : 1;
    CHECK(s.steps == 20);
    // + 1: f(1, x) computed for the last interpolation before the restart is not reused.
    CHECK(s.rhs_evals == per_step * s.steps + 1);
    CHECK(s.root_evals == s.steps + 2);  // one per step end, plus at t0 and at the restart
    CHECK(s.reinits == 1);
    CHECK(s.last_order == (method == "rk4" ? 4 : 1));
  }
}

TEST_CASE("RK4 Hermite dense output: exact at step ends, within 1e-8 inside (h = 0.01)") {
  // Cubic Hermite error is h^4/384 max|x''''| ~ 3e-11 and RK4's own global error at h = 0.01
  // is ~ 1e-10 on [0, 1], so 1e-8 bounds both with a wide margin.
  const OdeSystem sys = decay_system();
  auto solver = solvers::make_solver(fixed_settings("rk4", 0.01));
  const double x0[] = {1.0};
  solver->initialize(sys, 0.0, x0);
  double x[1];
  double worst = 0.0;
  double x_prev = 1.0;
  while (solver->time() < 1.0) {
    const double t0 = solver->time();
    const auto r = solver->step(1.0);
    solver->interpolate(r.t, x);
    CHECK(x[0] == solver->state()[0]);  // exact (==) at the new end
    solver->interpolate(t0, x);
    CHECK(x[0] == x_prev);  // and at the old end
    for (const double s : {0.1, 0.25, 0.5, 0.75, 0.9}) {
      const double t = t0 + s * (r.t - t0);
      solver->interpolate(t, x);
      worst = std::max(worst, std::abs(x[0] - std::exp(-t)));
    }
    x_prev = solver->state()[0];
  }
  INFO("worst interior Hermite error " << worst);
  CHECK(worst < 1e-8);
  CHECK_THROWS_AS(solver->interpolate(1.5, x), SolverError);
  CHECK_THROWS_AS(solver->interpolate(0.5, x), SolverError);
}

TEST_CASE("CVODE interpolate outside the last step throws CV_BAD_T") {
  const OdeSystem sys = decay_system();
  auto solver = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
  const double x0[] = {1.0};
  solver->initialize(sys, 0.0, x0);
  run_to(*solver, 1.0);
  double x[1];
  try {
    solver->interpolate(3.0, x);
    FAIL("no SolverError");
  } catch (const SolverError& e) {
    CHECK(e.flag_name() == "CV_BAD_T");
  }
  solver->interpolate(1.0, x);
  CHECK(x[0] == solver->state()[0]);
}

TEST_CASE("CVODE local_error_weights are finite and non-negative after a step") {
  const OdeSystem sys = oscillator_system();
  auto solver = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
  const double x0[] = {1.0, 0.0};
  solver->initialize(sys, 0.0, x0);
  double err[2] = {-1.0, -1.0};
  solver->local_error_weights(err);
  CHECK(err[0] == 0.0);  // nothing estimated before the first step
  run_to(*solver, 1.0);
  solver->local_error_weights(err);
  for (const double e : err) {
    CHECK(std::isfinite(e));
    CHECK(e >= 0.0);
    CHECK(e < 10.0);  // a successful step has weighted local error norm <= 1
  }
  CHECK(err[0] + err[1] > 0.0);
}

TEST_CASE("step() and interpolate() do not allocate") {
  const std::vector<SolverSettings> all = {
      cvode_settings("cvode-bdf", 1e-8, 1e-10), cvode_settings("cvode-adams", 1e-8, 1e-10),
      fixed_settings("rk4", 0.01), fixed_settings("euler", 0.01)};
  for (const auto& settings : all) {
    CAPTURE(settings.method);
    const OdeSystem sys = decay_system(1);
    auto solver = solvers::make_solver(settings);
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    double x[1];
    const long before = g_allocations.load();
    for (int i = 1; i <= 20; ++i) {
      const double t_stop = 0.1 * i;
      while (solver->time() < t_stop) {
        const auto r = solver->step(t_stop);
        solver->interpolate(r.t, x);
      }
    }
    const long after = g_allocations.load();
    CHECK(after - before == 0);
  }
}

TEST_CASE("max_num_steps limits the steps over the whole run, across reinitialize") {
  for (const std::string method : {"cvode-bdf", "cvode-adams", "rk4", "euler"}) {
    CAPTURE(method);
    SolverSettings settings = method.starts_with("cvode") ? cvode_settings(method, 1e-6, 1e-9)
                                                          : fixed_settings(method, 0.01);
    settings.max_num_steps = 5;
    const OdeSystem sys = decay_system();
    auto solver = solvers::make_solver(settings);
    const double x0[] = {1.0};
    solver->initialize(sys, 0.0, x0);
    for (int i = 0; i < 3; ++i) solver->step(10.0);
    solver->reinitialize(solver->time(), x0);
    solver->step(10.0);
    solver->step(10.0);
    CHECK_THROWS_WITH_AS(solver->step(10.0), doctest::Contains("TOO_MUCH_WORK"), SolverError);
    CHECK(solver->stats().steps == 5);
  }
  SolverSettings bad = cvode_settings("cvode-bdf", 1e-6, 1e-9);
  bad.max_num_steps = 0;
  CHECK_THROWS_AS(solvers::make_solver(bad), std::invalid_argument);
}

namespace {

// Sets g_count_mallocs for its lifetime and returns the C heap allocations counted meanwhile.
class MallocCounter {
 public:
  MallocCounter() {
    g_mallocs.store(0);
    g_count_mallocs.store(true);
  }
  ~MallocCounter() { g_count_mallocs.store(false); }
  MallocCounter(const MallocCounter&) = delete;
  MallocCounter& operator=(const MallocCounter&) = delete;
  long count() const { return g_mallocs.load(); }
};

template <class F>
long count_mallocs(F&& f) {
  const MallocCounter counter;
  f();
  return counter.count();
}

// C heap allocations per phase of a run 0 -> t_mid, reinitialize at t_mid, t_mid -> t_end,
// with dense output at the middle of every step.
struct MallocPhases {
  long initialize = 0;
  long first_step = 0;
  long later_steps = 0;
  long reinitialize = 0;
  long first_step_after_reinit = 0;
  long later_steps_after_reinit = 0;
};

MallocPhases malloc_phases(Solver& solver, const OdeSystem& sys, const std::vector<double>& x0,
                           double t_mid, double t_end) {
  std::vector<double> x(x0.size());  // allocated before counting
  MallocPhases m;
  const auto step_with_output = [&](double t_stop) {
    const double t_prev = solver.time();
    const auto r = solver.step(t_stop);
    solver.interpolate(0.5 * (t_prev + r.t), x);
  };
  const auto steps_to = [&](double t_stop) {
    while (solver.time() < t_stop) step_with_output(t_stop);
  };
  m.initialize = count_mallocs([&] { solver.initialize(sys, 0.0, x0); });
  m.first_step = count_mallocs([&] { step_with_output(t_mid); });
  m.later_steps = count_mallocs([&] { steps_to(t_mid); });
  const auto state = solver.state();
  std::copy(state.begin(), state.end(), x.begin());
  m.reinitialize = count_mallocs([&] { solver.reinitialize(t_mid, x); });
  m.first_step_after_reinit = count_mallocs([&] { step_with_output(t_end); });
  m.later_steps_after_reinit = count_mallocs([&] { steps_to(t_end); });
  return m;
}

}  // namespace

TEST_CASE("CVODE: no C heap allocation in step() after the first, Jacobians included") {
  // Before: SUNDIALS 6.4.1's own finite-difference Jacobian mallocs 3 blocks per evaluation.
  // Now the only allocations from initialize() on are CVODE's clone of the Jacobian matrix
  // (5 blocks) in the first step after initialize(); see cvode_solver.h.
#ifdef BLOCKSIM_NO_MALLOC_COUNT
  MESSAGE("malloc interposition not available in this build (sanitizer or not glibc): skipped");
#else
  // The interposition must see our mallocs and SUNDIALS' (which valgrind diverts to its own).
  CHECK(count_mallocs([] {
          void* volatile p = std::malloc(16);
          std::free(p);
        }) == 1);
  {
    const OdeSystem sys = oscillator_system();
    auto solver = solvers::make_solver(cvode_settings("cvode-bdf", 1e-6, 1e-9));
    const double x0[] = {1.0, 0.0};
    const long in_sundials = count_mallocs([&] { solver->initialize(sys, 0.0, x0); });
    const char* preload = std::getenv("LD_PRELOAD");
    if (in_sundials == 0 && preload != nullptr && std::strstr(preload, "vgpreload") != nullptr) {
      MESSAGE("under valgrind SUNDIALS' mallocs bypass the interposition: skipped");
      return;
    }
    REQUIRE(in_sundials > 0);
  }
  struct Case {
    std::string what;
    OdeSystem sys;
    std::vector<double> x0;
    SolverSettings settings;
    double t_mid, t_end;
    long min_jac_evals;
  };
  const double pi = std::numbers::pi;
  const std::vector<Case> cases = {
      {"oscillator with root, BDF", oscillator_with_root(), {1.0, 0.0},
       cvode_settings("cvode-bdf", 1e-8, 1e-10), 10 * pi, 20 * pi, 20},
      {"oscillator with root, Adams", oscillator_with_root(), {1.0, 0.0},
       cvode_settings("cvode-adams", 1e-8, 1e-10), 10 * pi, 20 * pi, 8},
      {"Robertson, BDF", robertson_system(), {1.0, 0.0, 0.0},
       cvode_settings("cvode-bdf", 1e-6, 1e-12), 1e3, 4e10, 15},
  };
  // The sparse paths and the restart policies that keep a Jacobian: KLU's first step also
  // allocates its symbolic analysis and factorisation, so only "some" is required there.
  std::vector<Case> sparse_cases;
  for (const std::string lin : {"klu", "band", "dense"}) {
    for (const std::string restart : {"always", "reuse", "auto"}) {
      SolverSettings s = cvode_settings("cvode-bdf", 1e-8, 1e-10);
      s.linear_solver = lin;
      s.restart = restart;
      sparse_cases.push_back({"chain of 60, " + lin + ", restart " + restart, chain_system(60),
                              std::vector<double>(60, 0.5), s, 5.0, 10.0, 5});
    }
  }
  for (const auto& c : cases) {
    CAPTURE(c.what);
    auto solver = solvers::make_solver(c.settings);
    const MallocPhases m = malloc_phases(*solver, c.sys, c.x0, c.t_mid, c.t_end);
    const auto s = solver->stats();
    MESSAGE(c.what << ": mallocs initialize " << m.initialize << ", first step " << m.first_step
                   << ", later steps " << m.later_steps << ", reinitialize " << m.reinitialize
                   << ", first step after it " << m.first_step_after_reinit << ", later steps "
                   << m.later_steps_after_reinit << "; steps " << s.steps << ", jac_evals "
                   << s.jac_evals << ", rhs_evals " << s.rhs_evals);
    CHECK(solver->time() == c.t_end);
    CHECK(s.jac_evals >= c.min_jac_evals);
    CHECK(m.first_step == 5);  // CVODE's saved Jacobian copy
    CHECK(m.later_steps == 0);
    CHECK(m.reinitialize == 0);
    CHECK(m.first_step_after_reinit == 0);
    CHECK(m.later_steps_after_reinit == 0);
  }
  for (const auto& c : sparse_cases) {
    CAPTURE(c.what);
    auto solver = solvers::make_solver(c.settings);
    const MallocPhases m = malloc_phases(*solver, c.sys, c.x0, c.t_mid, c.t_end);
    const auto s = solver->stats();
    MESSAGE(c.what << ": mallocs first step " << m.first_step << ", later " << m.later_steps
                   << ", reinitialize " << m.reinitialize << ", after it " << m.first_step_after_reinit
                   << " + " << m.later_steps_after_reinit << "; jac_evals " << s.jac_evals
                   << ", jac_reuses " << s.jac_reuses);
    CHECK(solver->time() == c.t_end);
    CHECK(s.jac_evals >= c.min_jac_evals);
    CHECK(m.first_step > 0);
    CHECK(m.later_steps == 0);
    CHECK(m.reinitialize == 0);
    CHECK(m.first_step_after_reinit == 0);
    CHECK(m.later_steps_after_reinit == 0);
  }
#endif
}

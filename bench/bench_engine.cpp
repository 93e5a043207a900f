// Engine overhead benchmark: a 1,000-block diagram against a hand-written CVODE right-hand
// side of the same system, same solver and settings, in one process.
//
// System: a chain of N = 333 first-order lags driven by a sine,
//   x_0 = sin(t),   x_i' = k (x_{i-1} - x_i),   i = 1..N,   k = 5 1/s
// as blocks: Sine + N x (Sum "+-", Gain k, Integrator) = 1 + 3 N = 1000 blocks.
// Both runs use solvers::CvodeSolver (BDF, Newton, dense, rtol 1e-6, atol 1e-8) to t = 10 s.
//
// Prints: CPU times of both runs (CPU time of the process, CLOCK_PROCESS_CPUTIME_ID: on a
// shared machine wall time counts other processes' time slices too), their difference in the
// final state, the cost of one right-hand-side evaluation (engine: ns per block evaluation,
// through the execution plan and through the generic calc functions), heap allocations per
// solver step (malloc calls, counted by interposing malloc), and last:
//   engine/handwritten CPU ratio (whole run): X

#include <dlfcn.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "bench/lag_chain.h"
#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/running/simulation.h"
#include "solvers/cvode_solver.h"

// ---- malloc counting (glibc): every heap allocation, C and C++, goes through malloc ------
namespace {
std::atomic<long> g_mallocs{0};
}
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

namespace {

constexpr int kStages = 333;
constexpr double kGain = 5.0;
constexpr double kRtol = 1e-6, kAtol = 1e-8;

// CPU seconds of the process.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double seconds_since(double t0) { return cpu_now() - t0; }

std::shared_ptr<engine::Diagram> build_diagram(double t_end) {
  auto d = bench::lag_chain(kStages, kGain);
  d->log(bench::lag_chain_last(kStages), "x_last");
  d->settings.t_end = t_end;
  d->settings.output_step = 0.1;
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = kRtol;
  d->settings.atol = kAtol;
  d->settings.linear_solver = "dense";  // like the hand-written run (bench_jacobian: sparse)
  return d;
}

__attribute__((noinline)) int handwritten_rhs(double t, const double* x, double* xdot) {
  xdot[0] = kGain * (std::sin(t) - x[0]);
  for (int i = 1; i < kStages; ++i) xdot[i] = kGain * (x[i - 1] - x[i]);
  return 0;
}

struct EngineRun {
  double cpu = 0;  // CPU seconds
  long steps = 0, mallocs = 0, rhs = 0;
  Eigen::VectorXd x;
};

EngineRun run_engine(double t_end) {
  const auto cd = engine::compile(build_diagram(t_end));
  engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "bench"));
  const long m0 = g_mallocs.load();
  const auto t0 = cpu_now();
  const engine::RunResult r = sim.run();
  EngineRun e;
  e.cpu = seconds_since(t0);
  e.mallocs = g_mallocs.load() - m0;
  if (!r.completed) {
    std::fprintf(stderr, "engine run failed: %s\n", r.error->what());
    std::exit(1);
  }
  e.steps = r.stats.solver.steps;
  e.rhs = r.stats.solver.rhs_evals;
  e.x = sim.final_state();
  return e;
}

EngineRun run_handwritten(double t_end) {
  solvers::SolverSettings s;
  s.method = "cvode-bdf";
  s.rtol = kRtol;
  s.atol = kAtol;
  solvers::OdeSystem sys;
  sys.num_states = kStages;
  sys.rhs = handwritten_rhs;
  std::vector<double> x0(kStages, 0.0), xi(kStages);
  const long m0 = g_mallocs.load();
  const auto t0 = cpu_now();
  auto solver = solvers::make_solver(s);
  solver->initialize(sys, 0.0, x0);
  // Same output schedule as the engine: dense output every 0.1 s.
  long k = 1;
  while (solver->time() < t_end) {
    const auto r = solver->step(t_end);
    while (k * 0.1 <= r.t && k * 0.1 <= t_end) solver->interpolate(0.1 * k++, xi);
  }
  EngineRun e;
  e.cpu = seconds_since(t0);
  e.mallocs = g_mallocs.load() - m0;
  e.steps = solver->stats().steps;
  e.rhs = solver->stats().rhs_evals;
  const auto xs = solver->state();
  e.x = Eigen::Map<const Eigen::VectorXd>(xs.data(), kStages);
  return e;
}

}  // namespace

int main() {
  const double t_end = 10.0;
  // Warm-up, then the best of 5 of each (the machine may be busy).
  run_engine(1.0);
  run_handwritten(1.0);
  EngineRun eng, hand;
  eng.cpu = hand.cpu = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    EngineRun a = run_engine(t_end), b = run_handwritten(t_end);
    if (a.cpu < eng.cpu) eng = a;
    if (b.cpu < hand.cpu) hand = b;
  }
  // Allocations per step: difference of two run lengths removes the set-up allocations.
  const EngineRun eng_short = run_engine(t_end / 2), hand_short = run_handwritten(t_end / 2);
  const double eng_per_step = static_cast<double>(eng.mallocs - eng_short.mallocs) /
                              static_cast<double>(eng.steps - eng_short.steps);
  const double hand_per_step = static_cast<double>(hand.mallocs - hand_short.mallocs) /
                               static_cast<double>(hand.steps - hand_short.steps);

  // One right-hand-side evaluation, timed alone.
  const auto cd = engine::compile(build_diagram(t_end));
  engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "bench"));
  std::vector<double> x(kStages), xdot(kStages), xdot_h(kStages);
  for (int i = 0; i < kStages; ++i) x[i] = std::cos(0.01 * i);
  sim.derivatives(0.3, x, xdot);
  handwritten_rhs(0.3, x.data(), xdot_h.data());
  double max_diff_rhs = 0;
  for (int i = 0; i < kStages; ++i) max_diff_rhs = std::max(max_diff_rhs, std::abs(xdot[i] - xdot_h[i]));
  // Best of 7 interleaved rounds of each: a round is short, so a busy machine slows a few.
  const int calls = 20000;
  double eng_rhs = 1e300, hand_rhs = 1e300;
  long rhs_mallocs = 0;
  volatile double sink = 0;
  for (int round = 0; round < 7; ++round) {
    const long m0 = g_mallocs.load();
    auto t0 = cpu_now();
    for (int c = 0; c < calls; ++c) sim.derivatives(0.3 + 1e-9 * c, x, xdot);
    eng_rhs = std::min(eng_rhs, seconds_since(t0) / calls);
    rhs_mallocs += g_mallocs.load() - m0;
    t0 = cpu_now();
    for (int c = 0; c < calls; ++c) {
      handwritten_rhs(0.3 + 1e-9 * c, x.data(), xdot_h.data());
      sink = sink + xdot_h[c % kStages];
    }
    hand_rhs = std::min(hand_rhs, seconds_since(t0) / calls);
  }
  const int nblocks = cd->num_blocks();
  // The same RHS with every output through its generic calc function (no plan kernels).
  engine::RunSettings generic_settings = engine::resolve_settings(cd->source->settings, {}, "bench");
  generic_settings.generic_calc = true;
  engine::Simulation generic(cd, generic_settings);
  generic.derivatives(0.3, x, xdot);
  const double t0 = cpu_now();
  for (int c = 0; c < calls; ++c) generic.derivatives(0.3 + 1e-9 * c, x, xdot);
  const double generic_rhs = seconds_since(t0) / calls;

  std::printf("system: chain of %d first-order lags, %d blocks, %d states; cvode-bdf rtol %g atol %g, t_end %g s\n",
              kStages, nblocks, cd->tables.num_x, kRtol, kAtol, t_end);
  std::printf("engine run:      %.4f s CPU  (%ld steps, %ld rhs evaluations)\n", eng.cpu, eng.steps, eng.rhs);
  std::printf("handwritten run: %.4f s CPU  (%ld steps, %ld rhs evaluations)\n", hand.cpu, hand.steps, hand.rhs);
  std::printf("final state: max |x_engine - x_handwritten| = %.3g; rhs at a test point: %.3g\n",
              (eng.x - hand.x).cwiseAbs().maxCoeff(), max_diff_rhs);
  std::printf("one rhs evaluation: engine %.0f ns (%.1f ns per block evaluation), handwritten %.0f ns, ratio %.1f\n",
              eng_rhs * 1e9, eng_rhs * 1e9 / nblocks, hand_rhs * 1e9, eng_rhs / hand_rhs);
  std::printf("one rhs evaluation through the generic calc functions (no plan): %.0f ns (%.1f ns per block)\n",
              generic_rhs * 1e9, generic_rhs * 1e9 / nblocks);
  std::printf(
      "heap allocations: %.3f per step (engine), %.3f per step (handwritten), %ld in %d rhs "
      "evaluations\n",
      eng_per_step, hand_per_step, rhs_mallocs, 7 * calls);
  std::printf("plan: %zu minor and %zu derivative steps for %d outputs (%d in batches)\n",
              cd->plan.minor.size(), cd->plan.derivatives.size(),
              static_cast<int>(cd->minor_order.size() + cd->state_blocks.size()),
              cd->plan.batched_steps);
  std::printf("engine/handwritten CPU ratio (whole run): %.2f\n", eng.cpu / hand.cpu);
  return 0;
}

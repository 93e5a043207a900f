// Engine overhead benchmark: a 1,000-block diagram against a hand-written CVODE right-hand
// side of the same system, same solver and settings, in one process.
//
// System: a chain of N = 333 first-order lags driven by a sine,
//   x_0 = sin(t),   x_i' = k (x_{i-1} - x_i),   i = 1..N,   k = 5 1/s
// as blocks: Sine + N x (Sum "+-", Gain k, Integrator) = 1 + 3 N = 1000 blocks.
// Both runs use solvers::CvodeSolver (BDF, Newton, dense, rtol 1e-6, atol 1e-8) to t = 10 s.
//
// Prints: wall times of both runs, their difference in the final state, the cost of one
// right-hand-side evaluation (engine: ns per block evaluation, through the execution plan and
// through the generic calc functions), heap allocations per solver step (malloc calls,
// counted by interposing malloc), and last:
//   engine/handwritten wall ratio: X

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "blocks/sources/sine.h"
#include "engine/compile.h"
#include "engine/diagram.h"
#include "engine/simulation.h"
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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::shared_ptr<engine::Diagram> build_diagram(double t_end) {
  auto d = std::make_shared<engine::Diagram>("lag_chain");
  d->add(std::make_unique<blocks::Sine>("src", 1.0, 1.0, 0.0, 0.0));
  std::string prev = "src.out";
  for (int i = 1; i <= kStages; ++i) {
    const std::string n = std::to_string(i);
    d->add(std::make_unique<blocks::Sum>("e" + n, "+-"));
    d->add(std::make_unique<blocks::Gain>("k" + n, kGain));
    d->add(std::make_unique<blocks::Integrator>("x" + n, Eigen::VectorXd::Zero(1)));
    d->connect(prev, "e" + n + ".in1");
    d->connect("x" + n + ".out", "e" + n + ".in2");
    d->connect("e" + n + ".out", "k" + n + ".in");
    d->connect("k" + n + ".out", "x" + n + ".in");
    prev = "x" + n + ".out";
  }
  d->log(prev, "x_last");
  d->settings.t_end = t_end;
  d->settings.output_step = 0.1;
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = kRtol;
  d->settings.atol = kAtol;
  d->settings.linear_solver = "dense";  // like the hand-written run (bench_jacobian: sparse)
  return d;
}

int handwritten_rhs(double t, const double* x, double* xdot) {
  xdot[0] = kGain * (std::sin(t) - x[0]);
  for (int i = 1; i < kStages; ++i) xdot[i] = kGain * (x[i - 1] - x[i]);
  return 0;
}

struct EngineRun {
  double wall = 0;
  long steps = 0, mallocs = 0, rhs = 0;
  Eigen::VectorXd x;
};

EngineRun run_engine(double t_end) {
  const auto cd = engine::compile(build_diagram(t_end));
  engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "bench"));
  const long m0 = g_mallocs.load();
  const auto t0 = std::chrono::steady_clock::now();
  const engine::RunResult r = sim.run();
  EngineRun e;
  e.wall = seconds_since(t0);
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
  const auto t0 = std::chrono::steady_clock::now();
  auto solver = solvers::make_solver(s);
  solver->initialize(sys, 0.0, x0);
  // Same output schedule as the engine: dense output every 0.1 s.
  long k = 1;
  while (solver->time() < t_end) {
    const auto r = solver->step(t_end);
    while (k * 0.1 <= r.t && k * 0.1 <= t_end) solver->interpolate(0.1 * k++, xi);
  }
  EngineRun e;
  e.wall = seconds_since(t0);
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
  eng.wall = hand.wall = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    EngineRun a = run_engine(t_end), b = run_handwritten(t_end);
    if (a.wall < eng.wall) eng = a;
    if (b.wall < hand.wall) hand = b;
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
  const int calls = 20000;
  const long m0 = g_mallocs.load();
  auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < calls; ++c) sim.derivatives(0.3 + 1e-9 * c, x, xdot);
  const double eng_rhs = seconds_since(t0) / calls;
  const long rhs_mallocs = g_mallocs.load() - m0;
  t0 = std::chrono::steady_clock::now();
  volatile double sink = 0;
  for (int c = 0; c < calls; ++c) {
    handwritten_rhs(0.3 + 1e-9 * c, x.data(), xdot_h.data());
    sink = sink + xdot_h[c % kStages];
  }
  const double hand_rhs = seconds_since(t0) / calls;
  const int nblocks = cd->num_blocks();
  // The same RHS with every output through its generic calc function (no plan kernels).
  engine::RunSettings generic_settings = engine::resolve_settings(cd->source->settings, {}, "bench");
  generic_settings.generic_calc = true;
  engine::Simulation generic(cd, generic_settings);
  generic.derivatives(0.3, x, xdot);
  t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < calls; ++c) generic.derivatives(0.3 + 1e-9 * c, x, xdot);
  const double generic_rhs = seconds_since(t0) / calls;

  std::printf("system: chain of %d first-order lags, %d blocks, %d states; cvode-bdf rtol %g atol %g, t_end %g s\n",
              kStages, nblocks, cd->tables.num_x, kRtol, kAtol, t_end);
  std::printf("engine run:      %.4f s  (%ld steps, %ld rhs evaluations)\n", eng.wall, eng.steps, eng.rhs);
  std::printf("handwritten run: %.4f s  (%ld steps, %ld rhs evaluations)\n", hand.wall, hand.steps, hand.rhs);
  std::printf("final state: max |x_engine - x_handwritten| = %.3g; rhs at a test point: %.3g\n",
              (eng.x - hand.x).cwiseAbs().maxCoeff(), max_diff_rhs);
  std::printf("one rhs evaluation: engine %.0f ns (%.1f ns per block evaluation), handwritten %.0f ns, ratio %.1f\n",
              eng_rhs * 1e9, eng_rhs * 1e9 / nblocks, hand_rhs * 1e9, eng_rhs / hand_rhs);
  std::printf("one rhs evaluation through the generic calc functions (no plan): %.0f ns (%.1f ns per block)\n",
              generic_rhs * 1e9, generic_rhs * 1e9 / nblocks);
  std::printf("heap allocations: %.3f per step (engine), %.3f per step (handwritten), %ld in %d rhs evaluations\n",
              eng_per_step, hand_per_step, rhs_mallocs, calls);
  std::printf("engine/handwritten wall ratio: %.2f\n", eng.wall / hand.wall);
  return 0;
}

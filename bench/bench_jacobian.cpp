// Jacobian cost of a 3,333-state chain (10,000 blocks): dense finite differences against the
// coloured ones on the structural pattern (engine/compiling/jacobian_pattern.h), with the dense, band and
// KLU linear solvers of solvers::CvodeSolver.
//
// System: the lag chain of bench_engine with N = 3333 stages, x_0 driven by a sine,
//   x_i' = k (x_{i-1} - x_i), k = 5 1/s: Sine + N x (Sum, Gain, Integrator) = 10,000 blocks.
// Per linear solver, in a child process of its own (so each peak RSS is its own): initialize,
// one step (CVODE's first Jacobian and factorisation); prints rhs calls per Jacobian, the
// step's wall time, the peak RSS, and last:
//   dense/coloured rhs calls per Jacobian: X
//
// `bench_jacobian --crossover [n,n,...]` measures where linear_solver="auto" should leave
// dense: for each n (default 10..400 states) and two diagrams, the lag chain above (`chain`,
// tridiagonal-like: band width 1) and the same chain closed into a ring (`ring`: x_1 also
// sees x_n, band width n - 1, which "auto" gives to KLU), one whole run per linear solver
// (t in [0, 10] s, rtol 1e-6, atol 1e-8, a 1 s sine input, outputs every 0.1 s) and one
// Jacobian alone (CvodeSolver::jacobian() after the first step: the finite differences and
// the matrix fill, no factorisation). CPU seconds of this thread, median of 5 runs (25
// Jacobians); prints a table, and last: dense/best CPU per run at the largest n.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/lag_chain.h"
#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/compiling/jacobian_pattern.h"
#include "engine/running/simulation.h"
#include "solvers/cvode_solver.h"

namespace {

constexpr int kStages = 3333;

std::shared_ptr<engine::Diagram> build_diagram(int stages = kStages, bool ring = false) {
  auto d = bench::lag_chain(stages, 5.0, ring);
  d->settings.t_end = 1.0;
  d->settings.output_step = 0.1;
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = 1e-6;
  d->settings.atol = 1e-8;
  return d;
}

// Runs in the child: prints one line, returns rhs calls per Jacobian.
int measure(const std::string& lin) {
  const auto cd = engine::compile(build_diagram());
  engine::RunSettings rs = engine::resolve_settings(cd->source->settings, {}, "bench");
  engine::Simulation sim(cd, rs);
  solvers::OdeSystem sys;
  sys.num_states = cd->tables.num_x;
  sys.rhs = [&sim, n = sys.num_states](double t, const double* x, double* xdot) {
    sim.derivatives(t, {x, static_cast<std::size_t>(n)}, {xdot, static_cast<std::size_t>(n)});
    return 0;
  };
  const auto tp = std::chrono::steady_clock::now();
  if (lin != "dense") engine::jacobian_pattern(*cd, sys.jac_colptr, sys.jac_rows, 1u << 30);
  const double t_pattern =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
  rs.solver.linear_solver = lin;
  rs.solver.restart = "always";
  solvers::CvodeSolver solver(solvers::CvodeSolver::Method::kBdf, rs.solver);
  std::vector<double> x0(static_cast<std::size_t>(sys.num_states), 0.0);
  solver.initialize(sys, 0.0, x0);
  const auto t0 = std::chrono::steady_clock::now();
  solver.step(1.0);  // CVODE's first step: one Jacobian and one factorisation
  const double t_step =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const auto st = solver.stats();
  std::printf("%-6s %5d states: %5d rhs per Jacobian (%ld Jacobians, %ld rhs in the first "
              "step), first step %8.4f s, pattern %.4f s, peak RSS %6.1f MB\n",
              lin.c_str(), sys.num_states, solver.jacobian_colours(), st.jac_evals, st.rhs_evals,
              t_step, t_pattern, static_cast<double>(ru.ru_maxrss) / 1024.0);
  std::fflush(stdout);
  return solver.jacobian_colours();
}

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Cost {
  double run = 0.0;  // CPU s per whole run
  double jac = 0.0;  // CPU s per Jacobian
  long jac_evals = 0, rhs_evals = 0, steps = 0;
};

Cost cost(int n, bool ring, const std::string& lin) {
  auto d = build_diagram(n, ring);
  d->settings.t_end = 10.0;
  d->settings.output_step = 0.1;
  const auto cd = engine::compile(d);
  engine::SimSettings over;
  over.linear_solver = lin;
  engine::RunSettings rs = engine::resolve_settings(cd->source->settings, over, "bench");
  Cost c;
  std::vector<double> runs;
  for (int rep = 0; rep < 5; ++rep) {
    engine::Simulation sim(cd, rs);
    const double t0 = thread_cpu();
    const engine::RunResult r = sim.run();
    runs.push_back(thread_cpu() - t0);
    if (!r.completed) {
      std::fprintf(stderr, "run failed: %s\n", r.error->what());
      std::exit(1);
    }
    c.jac_evals = r.stats.solver.jac_evals;
    c.rhs_evals = r.stats.solver.rhs_evals;
    c.steps = r.stats.solver.steps;
  }
  c.run = median(runs);
  // One Jacobian alone, on the solver's own system after its first step.
  engine::Simulation sim(cd, rs);
  solvers::OdeSystem sys;
  sys.num_states = cd->tables.num_x;
  sys.rhs = [&sim, m = sys.num_states](double t, const double* x, double* xdot) {
    sim.derivatives(t, {x, static_cast<std::size_t>(m)}, {xdot, static_cast<std::size_t>(m)});
    return 0;
  };
  if (lin != "dense") engine::jacobian_pattern(*cd, sys.jac_colptr, sys.jac_rows, 1u << 30);
  rs.solver.linear_solver = lin;
  solvers::CvodeSolver solver(solvers::CvodeSolver::Method::kBdf, rs.solver);
  std::vector<double> x0(static_cast<std::size_t>(sys.num_states), 0.1);
  solver.initialize(sys, 0.0, x0);
  solver.step(1.0);
  const std::vector<double> x(solver.state().begin(), solver.state().end());
  std::vector<double> jacs;
  for (int rep = 0; rep < 25; ++rep) {
    const double t0 = thread_cpu();
    const auto j = solver.jacobian(solver.time(), x);
    jacs.push_back(thread_cpu() - t0);
  }
  c.jac = median(jacs);
  return c;
}

int crossover(const std::vector<int>& sizes) {
  std::printf("%-5s %5s | %-28s | %-28s | %-28s | %s\n", "shape", "n", "dense: run ms, jac ms",
              "band: run ms, jac ms", "klu: run ms, jac ms", "fastest run");
  double last_ratio = 0.0;
  for (const bool ring : {false, true}) {
    for (int n : sizes) {
      std::printf("%-5s %5d", ring ? "ring" : "chain", n);
      double best = 1e300, dense = 0.0;
      std::string best_name;
      for (const std::string lin : {"dense", "band", "klu"}) {
        const Cost c = cost(n, ring, lin);
        std::printf(" | %9.3f %8.4f (%3ld J) ", 1e3 * c.run, 1e3 * c.jac, c.jac_evals);
        if (lin == "dense") dense = c.run;
        if (c.run < best) {
          best = c.run;
          best_name = lin;
        }
      }
      std::printf(" | %s\n", best_name.c_str());
      std::fflush(stdout);
      last_ratio = dense / best;
    }
  }
  std::printf("dense/best CPU per run at n = %d (ring): %.2f\n", sizes.back(), last_ratio);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--crossover") == 0) {
    std::vector<int> sizes = {10, 20, 30, 40, 60, 80, 120, 160, 240, 320, 400};
    if (argc > 2) {
      sizes.clear();
      std::stringstream in(argv[2]);
      for (std::string item; std::getline(in, item, ',');) sizes.push_back(std::stoi(item));
    }
    return crossover(sizes);
  }
  std::vector<int> colours;
  for (const std::string lin : {"band", "klu", "dense"}) {
    int fd[2];
    if (pipe(fd) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      const int c = measure(lin);
      if (write(fd[1], &c, sizeof c) != sizeof c) _exit(1);
      _exit(0);
    }
    close(fd[1]);
    int c = 0;
    if (read(fd[0], &c, sizeof c) != sizeof c) return 1;
    close(fd[0]);
    waitpid(pid, nullptr, 0);
    colours.push_back(c);
  }
  std::printf("dense/coloured rhs calls per Jacobian: %.1f\n",
              static_cast<double>(colours[2]) / colours[0]);
  return 0;
}

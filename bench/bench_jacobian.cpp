// Jacobian cost of a 3,333-state chain (10,000 blocks): dense finite differences against the
// coloured ones on the structural pattern (engine/jacobian_pattern.h), with the dense, band and
// KLU linear solvers of solvers::CvodeSolver.
//
// System: the lag chain of bench_engine with N = 3333 stages, x_0 driven by a sine,
//   x_i' = k (x_{i-1} - x_i), k = 5 1/s: Sine + N x (Sum, Gain, Integrator) = 10,000 blocks.
// Per linear solver, in a child process of its own (so each peak RSS is its own): initialize,
// one step (CVODE's first Jacobian and factorisation); prints rhs calls per Jacobian, the
// step's wall time, the peak RSS, and last:
//   dense/coloured rhs calls per Jacobian: X

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench/lag_chain.h"
#include "engine/compile.h"
#include "engine/diagram.h"
#include "engine/jacobian_pattern.h"
#include "engine/simulation.h"
#include "solvers/cvode_solver.h"

namespace {

constexpr int kStages = 3333;

std::shared_ptr<engine::Diagram> build_diagram() {
  auto d = bench::lag_chain(kStages, 5.0);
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

}  // namespace

int main() {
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

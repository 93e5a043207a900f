// Tests of CVODE's sparse paths (solvers/cvode_solver.h): the coloured finite-difference
// Jacobian against the dense one, klu and band runs against dense runs, and the restart
// policies (reuse, auto) against the historic full restart.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "solvers/cvode_solver.h"
#include "solvers/solver.h"

namespace {

using solvers::CvodeSolver;

// A random sparse nonlinear system: f_i = -c_i x_i + sum_{j in P_i} (a_ij x_j + b_ij sin x_j)
// with ~`per_row` off-diagonal entries per row, mildly stiff (c_i in [1, 100]). The pattern
// handed to the solver is P plus `extra` random entries (a superset, as the engine's is).
struct RandomSystem {
  int n = 0;
  std::vector<std::vector<int>> cols;  // per row i: the j of P_i (with i)
  std::vector<std::vector<double>> a, b;
  std::vector<double> c;
  solvers::OdeSystem sys;
};

RandomSystem random_system(int n, int per_row, int extra, unsigned seed) {
  RandomSystem r;
  r.n = n;
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0), stiff(1.0, 100.0);
  r.cols.resize(n);
  r.a.resize(n);
  r.b.resize(n);
  for (int i = 0; i < n; ++i) {
    r.c.push_back(stiff(gen));
    for (int k = 0; k < per_row; ++k) {
      r.cols[i].push_back(pick(gen));
      r.a[i].push_back(u(gen));
      r.b[i].push_back(u(gen));
    }
  }
  // Column pattern: transpose of the rows' dependencies, plus extra entries and duplicates.
  std::vector<std::vector<int>> by_col(n);
  for (int i = 0; i < n; ++i)
    for (int j : r.cols[i]) by_col[j].push_back(i);
  for (int k = 0; k < extra; ++k) by_col[pick(gen)].push_back(pick(gen));
  r.sys.num_states = n;
  r.sys.jac_colptr.push_back(0);
  for (int j = 0; j < n; ++j) {
    r.sys.jac_rows.insert(r.sys.jac_rows.end(), by_col[j].begin(), by_col[j].end());
    r.sys.jac_colptr.push_back(static_cast<int>(r.sys.jac_rows.size()));
  }
  return r;
}

// The rhs closure refers to the system by pointer, set after the RandomSystem is in place.
void bind_rhs(RandomSystem& r) {
  r.sys.rhs = [&r](double t, const double* x, double* xdot) {
    for (int i = 0; i < r.n; ++i) {
      double f = -r.c[i] * x[i] + std::sin(t + i);
      for (std::size_t k = 0; k < r.cols[i].size(); ++k) {
        const int j = r.cols[i][k];
        f += r.a[i][k] * x[j] + r.b[i][k] * std::sin(x[j]);
      }
      xdot[i] = f;
    }
    return solvers::kCallbackOk;
  };
}

solvers::SolverSettings settings(const std::string& lin, const std::string& restart = "always") {
  solvers::SolverSettings s;
  s.method = "cvode-bdf";
  s.rtol = 1e-8;
  s.atol = 1e-10;
  s.linear_solver = lin;
  s.restart = restart;
  return s;
}

std::vector<double> x0_of(int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::cos(0.7 * i);
  return x;
}

}  // namespace

TEST_CASE("coloured FD Jacobian (klu, band) equals the dense FD Jacobian on random sparse systems") {
  // Tolerance: the same forward differences at the same (t, x); the increments depend on CVODE's
  // error weights and step, which the solvers reach with roundoff-level differences, so entries
  // may differ by the FD truncation error's change, far below 1e-6 (1 + |J|). Entries outside
  // the pattern must be exactly zero in the coloured ones and below that bound in the dense one.
  for (unsigned seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    const int n = 30 + 10 * static_cast<int>(seed);
    RandomSystem r = random_system(n, 3, n, seed);
    bind_rhs(r);
    const auto x0 = x0_of(n);
    std::vector<std::vector<double>> jac;
    std::vector<int> colours;
    for (const std::string lin : {"dense", "klu", "band"}) {
      CvodeSolver s(CvodeSolver::Method::kBdf, settings(lin));
      s.initialize(r.sys, 0.0, x0);
      s.step(1.0);
      jac.push_back(s.jacobian(0.0, x0));
      colours.push_back(s.jacobian_colours());
    }
    CHECK(colours[0] == n);
    CHECK(colours[1] < n / 2);  // ~4 entries per row and column: a handful of colours
    CHECK(colours[2] == colours[1]);
    double worst = 0.0;
    for (int lin = 1; lin <= 2; ++lin)
      for (std::size_t k = 0; k < jac[0].size(); ++k)
        worst = std::max(worst, std::abs(jac[lin][k] - jac[0][k]) / (1.0 + std::abs(jac[0][k])));
    CHECK(worst <= 1e-6);
  }
}

TEST_CASE("klu and band runs equal dense runs within the solver tolerance, auto picks by size") {
  // Tolerance: solver_tol-like, 10 rtol relative + 10 atol absolute per state, on two runs of
  // the same problem that differ only in the linear algebra of the Newton iteration.
  RandomSystem r = random_system(80, 3, 20, 42);
  bind_rhs(r);
  const auto x0 = x0_of(80);
  std::vector<std::vector<double>> finals;
  for (const std::string lin : {"dense", "klu", "band", "auto"}) {
    CAPTURE(lin);
    CvodeSolver s(CvodeSolver::Method::kBdf, settings(lin));
    s.initialize(r.sys, 0.0, x0);
    while (s.time() < 5.0) s.step(5.0);
    const auto x = s.state();
    finals.emplace_back(x.begin(), x.end());
    if (lin == "auto") CHECK(s.linear_solver() != CvodeSolver::LinearSolver::kDense);
  }
  for (std::size_t k = 1; k < finals.size(); ++k)
    for (std::size_t i = 0; i < finals[0].size(); ++i)
      CHECK(std::abs(finals[k][i] - finals[0][i]) <= 1e-9 + 1e-7 * std::abs(finals[0][i]));

  // Below the crossover "auto" is dense; without a pattern klu and band are refused.
  RandomSystem small = random_system(CvodeSolver::kSparseCrossover - 1, 2, 0, 7);
  bind_rhs(small);
  CvodeSolver s(CvodeSolver::Method::kBdf, settings("auto"));
  s.initialize(small.sys, 0.0, x0_of(small.n));
  CHECK(s.linear_solver() == CvodeSolver::LinearSolver::kDense);
  small.sys.jac_colptr.clear();
  small.sys.jac_rows.clear();
  CvodeSolver k(CvodeSolver::Method::kBdf, settings("klu"));
  CHECK_THROWS_WITH_AS(k.initialize(small.sys, 0.0, x0_of(small.n)),
                       doctest::Contains("needs the Jacobian's sparsity pattern"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(CvodeSolver(CvodeSolver::Method::kBdf, settings("lu")),
                       doctest::Contains("unknown linear solver 'lu'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(CvodeSolver(CvodeSolver::Method::kBdf, settings("dense", "never")),
                       doctest::Contains("unknown restart policy 'never'"),
                       std::invalid_argument);
}

TEST_CASE("restart policies: reuse keeps the Jacobian, auto continues, both stay within tolerance") {
  // A forced system x_i' = f_i(x) + u with u a held input that changes at every 0.01 s hit by
  // a small amount (auto may continue) and by a large one every 0.1 s (auto must restart or
  // fall back). Against the always-restart run: 10 rtol relative + 10 atol absolute per state
  // (all three control the local error at rtol 1e-8; their global errors differ by less).
  RandomSystem r = random_system(12, 2, 0, 3);
  double u = 0.0;
  auto base = r;
  bind_rhs(base);
  const auto f = base.sys.rhs;
  r.sys.rhs = [&](double t, const double* x, double* xdot) {
    f(t, x, xdot);
    for (int i = 0; i < r.n; ++i) xdot[i] += u;
    return solvers::kCallbackOk;
  };
  const auto x0 = x0_of(12);
  std::vector<std::vector<double>> finals;
  std::vector<solvers::SolverStats> stats;
  for (const std::string policy : {"always", "reuse", "auto"}) {
    CAPTURE(policy);
    u = 0.0;
    CvodeSolver s(CvodeSolver::Method::kBdf, settings("dense", policy));
    s.initialize(r.sys, 0.0, x0);
    for (int k = 1; k <= 200; ++k) {
      const double t_hit = 0.01 * k;
      while (s.time() < t_hit) s.step(t_hit);
      u = (k % 10 == 0) ? std::sin(k) : u + 1e-9;
      const auto x = s.state();
      const std::vector<double> xs(x.begin(), x.end());
      s.input_changed(t_hit, xs);
    }
    const auto x = s.state();
    finals.emplace_back(x.begin(), x.end());
    stats.push_back(s.stats());
  }
  for (std::size_t k = 1; k < finals.size(); ++k)
    for (std::size_t i = 0; i < finals[0].size(); ++i)
      CHECK(std::abs(finals[k][i] - finals[0][i]) <= 1e-9 + 1e-7 * std::abs(finals[0][i]));
  CHECK(stats[0].reinits == 200);
  CHECK(stats[0].jac_reuses == 0);
  CHECK(stats[1].reinits == 200);
  CHECK(stats[1].jac_reuses > 100);
  CHECK(stats[1].jac_evals < stats[0].jac_evals);
  CHECK(stats[2].continued > 100);        // the 1e-6 changes
  CHECK(stats[2].reinits >= 20);          // the large changes every 0.1 s
  CHECK(stats[2].rhs_evals < stats[0].rhs_evals);
}

TEST_CASE("restart policies: after the first reinitialization, reuse starts at the learned step") {
  // Held input u changes at every 0.01 s hit; each hit re-initialises (input_changed()). Under
  // "always" CVODE estimates the first step every time (cvHin, >= 1 extra rhs call); under
  // "reuse" only on the first re-initialisation, later ones start at the step CVODE planned
  // after the previous first step. Counted: rhs calls from input_changed() to the end of the
  // first step after it.
  RandomSystem r = random_system(8, 2, 0, 5);
  double u = 0.0;
  long calls = 0;
  bind_rhs(r);
  const auto f = r.sys.rhs;
  r.sys.rhs = [&](double t, const double* x, double* xdot) {
    ++calls;
    f(t, x, xdot);
    for (int i = 0; i < r.n; ++i) xdot[i] += u;
    return solvers::kCallbackOk;
  };
  const auto x0 = x0_of(8);
  std::vector<std::vector<long>> first_step_calls;
  std::vector<std::vector<double>> finals;
  for (const std::string policy : {"always", "reuse", "reference"}) {
    CAPTURE(policy);
    u = 0.0;
    auto set = settings("dense", policy == "reference" ? "always" : policy);
    if (policy == "reference") {
      set.rtol = 1e-12;
      set.atol = 1e-14;
    }
    CvodeSolver s(CvodeSolver::Method::kBdf, set);
    s.initialize(r.sys, 0.0, x0);
    std::vector<long> per_hit;
    for (int k = 1; k <= 50; ++k) {
      const double t_hit = 0.01 * k;
      while (s.time() < t_hit) s.step(t_hit);
      u = std::sin(k);
      const auto x = s.state();
      const std::vector<double> xs(x.begin(), x.end());
      const long before = calls;
      s.input_changed(t_hit, xs);
      s.step(t_hit + 0.01);
      per_hit.push_back(calls - before);
    }
    const auto x = s.state();
    finals.emplace_back(x.begin(), x.end());
    first_step_calls.push_back(per_hit);
  }
  // A Jacobian evaluation (8 rhs calls) may fall into any window; compare the minimum.
  const auto min_of = [](const std::vector<long>& v, std::size_t from) {
    return *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(from), v.end());
  };
  CHECK(min_of(first_step_calls[1], 1) < min_of(first_step_calls[0], 1));
  // Accuracy against an rtol-1e-12 run: no worse than the full restart's, up to 25 % (both
  // control only the local error at rtol 1e-8; 50 restarts at order 1 leave a global error
  // near 1e-6 in both, and which steps they take differs).
  double err_always = 0.0, err_reuse = 0.0;
  for (std::size_t i = 0; i < finals[2].size(); ++i) {
    err_always = std::max(err_always, std::abs(finals[0][i] - finals[2][i]));
    err_reuse = std::max(err_reuse, std::abs(finals[1][i] - finals[2][i]));
  }
  CHECK(err_reuse <= 1.25 * err_always);
  CHECK(err_always < 1e-5);
}

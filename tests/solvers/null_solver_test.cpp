// NullSolver, the solver of diagrams without continuous states: its steps end at the stop
// time or at the next point of its max_step grid (origin + k * max_step, restarted at every
// stop and restart), crossings of t-only root functions are located by bisection, and the
// whole-run step limit holds. Times are compared exactly: each is one product and one sum.

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "solvers/null_solver.h"

using solvers::NullSolver;
using solvers::OdeSystem;
using solvers::SolverError;

TEST_CASE("NullSolver steps at most max_step, on a grid that restarts at each stop time") {
  OdeSystem sys;  // no states, no roots
  NullSolver s(0.3);
  s.initialize(sys, 0.0, {});
  std::vector<double> ends;
  while (s.time() < 1.0) ends.push_back(s.step(1.0).t);
  // 0.3, 0.6, 0.9 (as 0 + k * 0.3), then the stop time 1.0
  REQUIRE(ends.size() == 4);
  CHECK(ends[0] == 0.3);
  CHECK(ends[1] == 2 * 0.3);
  CHECK(ends[2] == 3 * 0.3);
  CHECK(ends[3] == 1.0);
  // From the stop time 1.0 the grid is 1.0 + k * 0.3.
  CHECK(s.step(2.0).t == 1.0 + 0.3);
  // Within 1e-9 * max_step of the stop time: one step lands on it.
  NullSolver l(0.25);
  l.initialize(sys, 0.0, {});
  const auto r = l.step(0.25 + 1e-12);
  CHECK(r.t == 0.25 + 1e-12);
  CHECK(r.reached_stop);
  CHECK(l.stats().steps == 1);
}

TEST_CASE("NullSolver without max_step goes to the stop time in one step") {
  OdeSystem sys;
  NullSolver s;
  s.initialize(sys, 0.0, {});
  const auto r = s.step(10.0);
  CHECK(r.t == 10.0);
  CHECK(r.reached_stop);
  CHECK(s.stats().steps == 1);
}

TEST_CASE("NullSolver locates a crossing between two grid points, and its step limit holds") {
  OdeSystem sys;
  sys.num_roots = 1;
  sys.roots = [](double t, const double*, double* g) {
    g[0] = t - 0.42;
    return solvers::kCallbackOk;
  };
  NullSolver s(0.1);
  s.initialize(sys, 0.0, {});
  solvers::StepResult r;
  do r = s.step(1.0);
  while (!r.root_found && s.time() < 1.0);
  REQUIRE(r.root_found);
  CHECK(s.roots_fired()[0] == 1);
  CHECK(std::abs(r.t - 0.42) <= 1e-13);  // the bisection's tolerance
  CHECK(r.t >= 0.42);                    // the end on the far side of the root
  CHECK(s.stats().steps == 5);           // 0.1 .. 0.4, then the step to the root
  CHECK_FALSE(r.reached_stop);

  const OdeSystem none;  // kept by reference: must outlive the solver
  NullSolver limited(0.1, 3);
  limited.initialize(none, 0.0, {});
  for (int i = 0; i < 3; ++i) limited.step(1.0);
  CHECK_THROWS_WITH_AS(limited.step(1.0), doctest::Contains("TOO_MUCH_WORK"), SolverError);
  CHECK_THROWS_AS(NullSolver(-1.0), std::invalid_argument);
}

// engine::jacobian_pattern (engine/compiling/jacobian_pattern.h) on random diagrams of Integrators,
// Gains and Sums: the structural pattern holds every numeric non-zero of df/dx, and CVODE runs
// with klu and band equal the dense run within the solver tolerance.

#include "engine/compiling/jacobian_pattern.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "blocks/sources/sine.h"
#include "engine/compiling/compile.h"
#include "engine/running/simulation.h"

namespace {

// n integrators x_i; each x_i' = g_i * (sum of 1..3 random earlier signals - x_i), where the
// signals are integrator outputs or outputs of earlier Sum/Gain stages (feedthrough paths).
std::shared_ptr<engine::Diagram> random_diagram(int n, unsigned seed, const std::string& lin) {
  std::mt19937 gen(seed);
  auto d = std::make_shared<engine::Diagram>("random_" + std::to_string(seed));
  d->add(std::make_unique<blocks::Sine>("src", 1.0, 1.0, 0.0, 0.0));
  std::vector<std::string> signals{"src.out"};
  for (int i = 0; i < n; ++i)
    d->add(std::make_unique<blocks::Integrator>("x" + std::to_string(i),
                                                Eigen::VectorXd::Constant(1, std::cos(i))));
  for (int i = 0; i < n; ++i) signals.push_back("x" + std::to_string(i) + ".out");
  std::uniform_real_distribution<double> gain(0.5, 5.0);
  for (int i = 0; i < n; ++i) {
    const std::string s = std::to_string(i);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(signals.size()) - 1);
    const int k = 1 + static_cast<int>(gen() % 3);
    d->add(std::make_unique<blocks::Sum>("e" + s, std::string(k, '+') + "-"));
    for (int j = 1; j <= k; ++j) d->connect(signals[pick(gen)], "e" + s + ".in" + std::to_string(j));
    d->connect("x" + s + ".out", "e" + s + ".in" + std::to_string(k + 1));
    d->add(std::make_unique<blocks::Gain>("g" + s, gain(gen)));
    d->connect("e" + s + ".out", "g" + s + ".in");
    d->connect("g" + s + ".out", "x" + s + ".in");
    signals.push_back("g" + s + ".out");  // later stages may read through this feedthrough
  }
  d->log("x0.out", "x0");
  d->settings.t_end = 0.5;
  d->settings.output_step = 0.25;
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = 1e-8;
  d->settings.atol = 1e-10;
  d->settings.linear_solver = lin;
  d->settings.restart = "always";
  return d;
}

}  // namespace

TEST_CASE("jacobian_pattern holds every numeric non-zero of df/dx on random diagrams") {
  // Numeric Jacobian by central differences, h = 1e-6: the system is linear, so every entry is
  // exact to roundoff (~1e-9 here); an entry above 1e-6 is a true non-zero and must be in the
  // pattern, and the pattern must not be dense (the test can fail both ways).
  for (unsigned seed = 1; seed <= 8; ++seed) {
    CAPTURE(seed);
    const int n = 50;
    const auto cd = engine::compile(random_diagram(n, seed, "dense"));
    std::vector<int> colptr, rows;
    REQUIRE(engine::jacobian_pattern(*cd, colptr, rows, static_cast<std::size_t>(n) * n));
    REQUIRE(colptr.size() == static_cast<std::size_t>(n) + 1);
    CHECK(rows.size() < static_cast<std::size_t>(n) * n / 4);
    engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "test"));
    std::vector<double> x(n), xp(n), xm(n), fp(n), fm(n);
    for (int i = 0; i < n; ++i) x[i] = std::sin(1.0 + i);
    int nonzeros = 0;
    for (int j = 0; j < n; ++j) {
      xp = x;
      xm = x;
      xp[j] += 1e-6;
      xm[j] -= 1e-6;
      sim.derivatives(0.3, xp, fp);
      sim.derivatives(0.3, xm, fm);
      for (int i = 0; i < n; ++i) {
        if (std::abs(fp[i] - fm[i]) / 2e-6 <= 1e-6) continue;
        ++nonzeros;
        bool in = false;
        for (int p = colptr[j]; p < colptr[j + 1]; ++p) in = in || rows[p] == i;
        CAPTURE(i);
        CAPTURE(j);
        CHECK(in);
      }
    }
    CHECK(nonzeros >= n);  // at least each x_i on its own derivative
  }
}

TEST_CASE("klu and band runs of random diagrams equal the dense run within the solver tolerance") {
  // 10 rtol relative + 10 atol absolute on the final state (solver_tol of the style guide).
  for (unsigned seed = 11; seed <= 13; ++seed) {
    CAPTURE(seed);
    std::vector<Eigen::VectorXd> finals;
    for (const std::string lin : {"dense", "klu", "band", "auto"}) {
      CAPTURE(lin);
      const auto cd = engine::compile(random_diagram(60, seed, lin));
      engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "test"));
      const auto r = sim.run();
      INFO((r.error ? r.error->what() : ""));
      REQUIRE(r.completed);
      finals.push_back(sim.final_state());
    }
    for (std::size_t k = 1; k < finals.size(); ++k)
      for (Eigen::Index i = 0; i < finals[0].size(); ++i)
        CHECK(std::abs(finals[k][i] - finals[0][i]) <= 1e-9 + 1e-7 * std::abs(finals[0][i]));
  }
}

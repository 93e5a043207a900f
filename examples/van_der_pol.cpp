// The Van der Pol oscillator built in C++ (no XML), run with CVODE, final state printed.
//
//   x'' - mu (1 - x^2) x' + x = 0,   x(0) = 2, x'(0) = 0,   mu = 1
//
// Same diagram as diagrams/demo/van_der_pol.xml, using only the public headers.

#include <cstdio>
#include <memory>

#include "blocks/continuous/integrator.h"
#include "blocks/math/fcn.h"
#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/loading/expression.h"
#include "engine/running/simulation.h"

int main() {
  engine::ExpressionScope params;
  params.set("mu", 1.0);

  auto d = std::make_shared<engine::Diagram>("van_der_pol");
  d->add(std::make_unique<blocks::Integrator>("x1", Eigen::VectorXd::Constant(1, 2.0)));
  d->add(std::make_unique<blocks::Integrator>("x2", Eigen::VectorXd::Constant(1, 0.0)));
  d->add(std::make_unique<blocks::Fcn>("f", 2, "mu*(1-u1^2)*u2-u1", &params));
  d->connect("x2.out", "x1.in");
  d->connect("x1.out", "f.in1");
  d->connect("x2.out", "f.in2");
  d->connect("f.out", "x2.in");
  d->log("x1.out", "x");
  d->log("x2.out", "v");
  d->settings.t_end = 20.0;
  d->settings.output_step = 0.01;
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = 1e-8;
  d->settings.atol = 1e-10;

  try {
    const auto compiled = engine::compile(d);
    engine::Simulation sim(compiled, engine::resolve_settings(d->settings, {}, "van_der_pol"));
    const engine::RunResult r = sim.run();
    if (!r.completed) {
      std::fprintf(stderr, "%s\n", r.error->what());
      return 3;
    }
    const Eigen::VectorXd x = sim.final_state();
    std::printf("t = %.2f s: x = %.10f, x' = %.10f (%ld steps, %ld rhs evaluations, %lld rows)\n",
                r.t_reached, x[0], x[1], r.stats.solver.steps, r.stats.solver.rhs_evals,
                r.log.rows());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}

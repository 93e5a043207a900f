// What a major step and an output row evaluate (Van der Pol): a major step with
// nothing to read its outputs (no major-step block, hit, event, output row at that time, and not
// the last step) evaluates none; an Integrator output that is logged is read from its state;
// a plain Integrator is not called at major steps. None of it may change a bit of the result.

#include <cstring>
#include <memory>
#include <string>

#include <doctest/doctest.h>

#include "engine/compiling/compile.h"
#include "engine/running/simulation.h"
#include "tests/support/run_diagram.h"

namespace {

// Van der Pol as two integrators and an Fcn; `extra` is added inside the diagram.
std::string vdp(const std::string& extra) {
  return R"xml(
    <diagram name="vdp" t_end="5" solver="cvode-bdf" rtol="1e-6" atol="1e-10" output_step="0.1">
      <block id="x1" type="Integrator" x0="2"/>
      <block id="x2" type="Integrator" x0="0"/>
      <block id="f"  type="Fcn" inputs="2" expr="(1-u1^2)*u2-u1"/>
      <connect from="x2.out" to="x1.in"/>
      <connect from="x1.out" to="f.in1"/>
      <connect from="x2.out" to="f.in2"/>
      <connect from="f.out"  to="x2.in"/>
      <log signal="x1.out" name="x"/>
      <log signal="x2.out" name="v"/>)xml" +
         extra + "</diagram>";
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

TEST_CASE("a major step nothing reads evaluates no outputs, and the results keep every bit") {
  const auto plain = tests::run_text(vdp(""));
  // A Saturation with limits it never reaches has a mode (memory), so it is called at every
  // major step and forces that step's outputs; it adds no state, so CVODE's steps are the same.
  const auto forced = tests::run_text(vdp(R"xml(
      <block id="s" type="Saturation" lower="-1e9" upper="1e9"/>
      <connect from="x1.out" to="s.in"/>)xml"));
  REQUIRE(plain.result.completed);
  REQUIRE(forced.result.completed);
  CHECK(plain.result.stats.major_outputs_skipped > 0);
  CHECK(forced.result.stats.major_outputs_skipped == 0);
  CHECK(plain.result.stats.major_steps == forced.result.stats.major_steps);
  CHECK(same_bits(plain.col("x"), forced.col("x")));
  CHECK(same_bits(plain.col("v"), forced.col("v")));
  // The plain Integrators are not major-step blocks; the logs read their states, so an output
  // row between major steps evaluates nothing.
  CHECK(plain.compiled->major_blocks.empty());
  CHECK(plain.compiled->plan.rows_subset);
  CHECK(plain.compiled->plan.rows.empty());
  CHECK(plain.result.stats.row_subset_evaluations > 0);
}

TEST_CASE("after a run whose major steps skipped their outputs, the final values are current") {
  const auto cd = tests::compile_text(vdp(""));
  engine::RunSettings s;
  s.t_end = 5.0;
  s.output_step = 0.3;  // 5 is not an output time: the last step has no row
  s.solver.rtol = 1e-6;
  s.solver.atol = 1e-10;
  engine::Simulation sim(cd, s);
  const auto r = sim.run();
  REQUIRE(r.completed);
  CHECK(r.stats.major_outputs_skipped > 0);
  const Eigen::VectorXd x = sim.final_state();
  const double u1 = sim.final_value("x1.out")[0], u2 = sim.final_value("x2.out")[0];
  CHECK(u1 == x[0]);
  CHECK(u2 == x[1]);
  CHECK(sim.final_value("f.out")[0] == (1 - u1 * u1) * u2 - u1);  // muparser: VARPOW2 is u1*u1
}

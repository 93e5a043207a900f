// The example block of docs/adding-a-block.md (examples/blocks/softsign.cpp), built as a block of
// the library would be: one .cpp, registered by its own declaration, nothing else edited.

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/analysis/linearize.h"
#include "engine/infra/errors.h"
#include "engine/loading/datasheet.h"
#include "engine/running/settings.h"
#include "solvers/solver.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"

namespace {

std::string read(const std::string& relative) {
  std::ifstream f(tests::source_path(relative), std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string diagram(const std::string& solver, const std::string& body) {
  return "<diagram name=\"softsign\" t_end=\"2\" output_step=\"0.01\" solver=\"" + solver +
         "\" step=\"0.001\" rtol=\"1e-10\" atol=\"1e-12\" max_step=\"0.01\">" + body +
         "</diagram>";
}

}  // namespace

TEST_CASE("example block Softsign: registered by its declaration alone, with its datasheet") {
  const engine::Registry& reg = tests::registry();
  REQUIRE(reg.find("Softsign") != nullptr);
  const std::string sheet = engine::format_datasheet(reg, "Softsign");
  CHECK(sheet.find("y[k] = u[k] / (1 + |u[k]| / scale)") != std::string::npos);
  CHECK(sheet.find("as in") != std::string::npos);  // the output's size rule, from its declaration
  CHECK(sheet.find("scale") != std::string::npos);
}

TEST_CASE("example block Softsign: y = u / (1 + |u| / scale) under every solver, without states") {
  // Stateless: each row is the closed form of that row's time, to rounding (the same std::sin).
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    CAPTURE(s.name);
    const auto run = tests::run_text(diagram(s.name,
                                             "<block id=\"u\" type=\"Sine\" amplitude=\"3\" frequency=\"2\"/>"
                                             "<block id=\"s\" type=\"Softsign\" scale=\"0.5\"/>"
                                             "<connect from=\"u.out\" to=\"s.in\"/>"
                                             "<log signal=\"s.out\" name=\"y\"/>"));
    const Eigen::VectorXd t = run.col("t"), y = run.col("y");
    REQUIRE(t.size() == 201);
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      const double u = 3 * std::sin(2 * t[k]);
      CHECK(y[k] == doctest::Approx(u / (1 + std::abs(u) / 0.5)).epsilon(1e-14));
    }
  }
}

TEST_CASE("example block Softsign: integrated, x(t) = softsign(2) t under every solver") {
  // x' = 2 / (1 + 2 / 1) = 2/3 is constant, so every solver integrates it exactly up to
  // rounding over 200 steps (1e-12 absolute covers the accumulated rounding of t).
  for (const solvers::SolverInfo& s : solvers::solver_table()) {
    CAPTURE(s.name);
    const auto run = tests::run_text(diagram(s.name,
                                             "<block id=\"u\" type=\"Constant\" value=\"2\"/>"
                                             "<block id=\"s\" type=\"Softsign\"/>"
                                             "<block id=\"x\" type=\"Integrator\"/>"
                                             "<connect from=\"u.out\" to=\"s.in\"/>"
                                             "<connect from=\"s.out\" to=\"x.in\"/>"
                                             "<log signal=\"x.out\" name=\"x\"/>"));
    const Eigen::VectorXd t = run.col("t"), x = run.col("x");
    for (Eigen::Index k = 0; k < t.size(); ++k) CHECK(std::abs(x[k] - 2.0 / 3.0 * t[k]) < 1e-12);
  }
}

TEST_CASE("example block Softsign: a scale at its documented bound is refused, located") {
  CHECK_THROWS_WITH_AS(tests::make_block("Softsign", {{"scale", "0"}}),
                       doctest::Contains("expected a finite number > 0, got 0"),
                       engine::ParameterError);
  try {
    tests::run_text(diagram("rk4", "<block id=\"u\" type=\"Constant\" value=\"2\"/>\n"
                                   "<block id=\"s\" type=\"Softsign\" scale=\"-1\"/>"),
                    {}, {}, "bad.xml");
    FAIL("a negative scale loaded");
  } catch (const engine::DiagramError& e) {
    const std::string what = e.what();
    // The message docs/adding-a-block.md shows.
    CHECK(what.find("bad.xml:2: block 's' (Softsign): attribute 'scale': expected a finite "
                    "number > 0, got -1") != std::string::npos);
  }
}

TEST_CASE("docs/adding-a-block.md shows the example block as it is built") {
  // The guide quotes examples/blocks/softsign.cpp whole, between the first ```cpp fence after
  // its name and the closing fence: the quoted code is the code the test suite builds.
  const std::string doc = read("docs/adding-a-block.md");
  const std::string code = read("examples/blocks/softsign.cpp");
  const auto at = doc.find("```cpp\n", doc.find("examples/blocks/softsign.cpp"));
  REQUIRE(at != std::string::npos);
  const auto start = at + 7, end = doc.find("```\n", start);
  REQUIRE(end != std::string::npos);
  CHECK(doc.substr(start, end - start) == code);
}

TEST_CASE("example block Softsign: its declared slope is what linearize uses, exactly") {
  // y = u / (1 + |u| / scale) at u = 3 sin(2 t): dy/du = 1 / (1 + |u| / scale)^2 on both
  // sides of 0. A declared Jacobian leaves nothing to differentiate numerically, so the
  // error estimate is 0 and D is the closed form to rounding (a few ulp: 1e-15 relative).
  const auto cd = tests::compile_text(diagram("cvode-bdf",
                                              "<block id=\"u\" type=\"Sine\" amplitude=\"3\" frequency=\"2\"/>"
                                              "<block id=\"s\" type=\"Softsign\" scale=\"0.5\"/>"
                                              "<connect from=\"u.out\" to=\"s.in\"/>"));
  const engine::RunSettings rs = engine::resolve_settings(cd->source->settings, {}, cd->file);
  for (const double at : {0.0, 0.3, 1.9}) {
    CAPTURE(at);
    engine::LinearizeRequest q;
    q.inputs = {"u.out"};
    q.outputs = {"s.out"};
    q.at = at;
    const engine::LinearModel lm = engine::linearize(cd, rs, q);
    const double u = 3 * std::sin(2 * at), d = 1 + std::abs(u) / 0.5;
    REQUIRE(lm.D.rows() == 1);
    CHECK(lm.D.coeff(0, 0) == doctest::Approx(1 / (d * d)).epsilon(1e-15));
    CHECK(lm.error_estimate == 0.0);
  }
}

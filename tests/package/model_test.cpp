// blocksim::Model (blocksim/blocksim.h): load an experiment file with its figures, set by path,
// re-initialise or recompile, run, read columns.

#include <doctest/doctest.h>

#include "blocksim/blocksim.h"
#include "engine/infra/errors.h"

namespace {
const std::string kLine = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/cobot/exp_5_3_line_free_resize.xml";
}

TEST_CASE("Model: an experiment file loads with its figures, and set by path re-initialises") {
  auto m = blocksim::Model::load(kLine);
  CHECK_FALSE(m.diagram().extras.empty());  // the <figure> declarations are kept
  const auto before = m.compiled();
  m.set("dl", 0.04);
  CHECK_FALSE(m.last_recompiled());  // no size changed: the blocks were swapped in
  CHECK(m.last_reinit().changed_blocks > 0);
  CHECK(m.compiled()->order.size() == before->order.size());
  const blocksim::Result r = m.run();
  REQUIRE(r.completed());
  const Eigen::VectorXd l1 = r.column("l1");
  // Free resize of wheel 1 by dl (P-1): l1 rises from l0 = 0.2 m to at most l0 + dl.
  CHECK(l1.minCoeff() == doctest::Approx(0.2).epsilon(1e-9));
  CHECK(l1.maxCoeff() == doctest::Approx(0.24).epsilon(1e-6));
  CHECK(r.t().size() == l1.size());
}

TEST_CASE("Model: an unknown path throws with a suggestion and leaves the model as it was") {
  auto m = blocksim::Model::load(kLine);
  CHECK_THROWS_WITH_AS(m.set("rs.s0", 0.2), doctest::Contains("did you mean"),
                       engine::DiagramError);
  CHECK(m.overrides().empty());
  blocksim::Options no_figures;
  no_figures.figures = false;
  CHECK_THROWS_AS(blocksim::Model::load(kLine, no_figures), engine::DiagramError);
}

TEST_CASE("Model: include paths reach every load, with_logs logs more in a copy") {
  const std::string demo = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/demo/van_der_pol.xml";
  auto m = blocksim::Model::load(demo);
  const auto logged = m.with_logs({{"f.out", "force"}}, {"x1"});
  CHECK(m.run({}).columns() == std::vector<std::string>{"t", "x", "v"});  // the original as it was
  const blocksim::Result r = logged.run({});
  REQUIRE(r.completed());
  REQUIRE(r.columns().size() == 5);
  CHECK(r.columns()[3] == "force");
  // The integrator's one state is its output x.
  CHECK(r.column(r.columns()[4]) == r.column("x"));
  CHECK_THROWS_AS(m.with_logs({{"nope.out", "n"}}, {}), engine::DiagramError);
  blocksim::Options o;
  o.include_paths = {std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/demo"};
  CHECK(blocksim::Model::load(demo, o).options().include_paths == o.include_paths);
}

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

// What the command line passes (cli::model_options): the --set values at load, a subsystem
// file's free inputs, the names the extra logs are located at, and a load without compiling.
TEST_CASE("Model: Options::sets are applied at load and are the first overrides") {
  const std::string demo = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/demo/van_der_pol.xml";
  blocksim::Options o;
  o.sets = {{"mu", "2.5"}};
  const auto m = blocksim::Model::load(demo, o);
  CHECK(m.overrides() == o.sets);
  const engine::ParameterEntry* mu = m.parameters().find("mu");
  REQUIRE(mu);
  CHECK(mu->value == "2.5");
  CHECK(mu->origin == "--set");
  // A set() afterwards adds to them.
  auto n = m;
  n.set("mu", 3.0);
  REQUIRE(n.overrides().size() == 2);
  CHECK(n.overrides()[0] == std::pair<std::string, std::string>{"mu", "2.5"});
  // read(): the same load, nothing compiled.
  const auto d = blocksim::Model::read(demo, o);
  REQUIRE(d->parameters);
  REQUIRE(d->parameters->find("mu"));
  CHECK(d->parameters->find("mu")->value == "2.5");
  o.sets = {{"mue", "1"}};
  CHECK_THROWS_WITH_AS(blocksim::Model::read(demo, o), doctest::Contains("did you mean"),
                       engine::DiagramError);
}

TEST_CASE("Model: Options::free_inputs binds a subsystem file's inports to placeholders") {
  const std::string sub =
      std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/cobot/fig_5_4_steering_rate.xml";
  CHECK_THROWS_AS(blocksim::Model::load(sub), engine::DiagramError);  // inports not connected
  blocksim::Options o;
  o.free_inputs = true;
  const auto m = blocksim::Model::load(sub, o);
  CHECK(m.free_inputs() == std::vector<std::string>{"R", "T", "kN", "E", "dE", "ddE", "U"});
  CHECK(m.diagram().find_block("free_R") != nullptr);
  // A file without inports is left as it is.
  const std::string demo = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/demo/van_der_pol.xml";
  const auto plain = blocksim::Model::load(demo, o);
  CHECK(plain.free_inputs().empty());
  CHECK(plain.diagram().find_block("free_R") == nullptr);
}

TEST_CASE("Model: a bad extra log is located at Options::log_origin / log_state_origin") {
  const std::string demo = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/demo/van_der_pol.xml";
  auto message = [&](const blocksim::Options& o) {
    try {
      (void)blocksim::Model::load(demo, o);
    } catch (const engine::DiagramError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  blocksim::Options o;
  o.logs = {{"nope.out", "n"}};
  CHECK(message(o).rfind("log: ", 0) == 0);
  o.log_origin = "--log";
  CHECK(message(o).rfind("--log: ", 0) == 0);
  o.logs.clear();
  o.log_states = {"nope"};
  CHECK(message(o).rfind("log-state: ", 0) == 0);
  o.log_state_origin = "--log-state";
  CHECK(message(o).rfind("--log-state: ", 0) == 0);
}

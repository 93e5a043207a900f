// blocksim::Model::set without loading the files again (engine::reparameterize): the
// run after a set() must equal, bit for bit, the run of a fresh load with `--set` of the same
// value, for every kind of parameter; only the dependents are evaluated again and only their
// blocks made again; a size or structure change compiles anew, a run setting loads anew.

#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "blocks/register_all.h"
#include "blocksim/blocksim.h"
#include "engine/loading/parameters.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"

namespace {

const std::string kTop = std::string(BLOCKSIM_SOURCE_DIR) + "/tests/data/model/sweep_top.xml";
using Sets = std::vector<std::pair<std::string, std::string>>;

// The reference: load with --set (LoadOptions::overrides), compile, run with the file's settings.
struct Fresh {
  std::shared_ptr<engine::Diagram> diagram;
  engine::RunResult result;
};
Fresh fresh_run(const Sets& sets) {
  engine::Registry reg;
  blocks::register_all(reg);
  engine::LoadOptions lo;
  lo.overrides = sets;
  lo.extra_tags = engine::kDiagramExtraTags;
  Fresh f;
  f.diagram = std::shared_ptr<engine::Diagram>(engine::load_diagram(kTop, reg, lo));
  engine::Simulation sim(engine::compile(f.diagram),
                         engine::resolve_settings(f.diagram->settings, {}, kTop));
  f.result = sim.run();
  return f;
}

bool same_bits(const engine::RunResult& a, const engine::RunResult& b) {
  return a.completed == b.completed && a.log.columns == b.log.columns &&
         a.log.data.size() == b.log.data.size() &&
         std::memcmp(a.log.data.data(), b.log.data.data(), a.log.data.size() * sizeof(double)) ==
             0;
}

// The model's run and resolved values equal those of a fresh load with all its sets.
void check_same_as_fresh(const blocksim::Model& m) {
  const Fresh f = fresh_run(m.overrides());
  const blocksim::Result r = m.run();
  REQUIRE(r.completed());
  CHECK(same_bits(r.raw(), f.result));
  const auto& mine = m.parameters().entries();
  const auto& theirs = f.diagram->parameters->entries();
  REQUIRE(mine.size() == theirs.size());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    INFO(mine[i].path);
    CHECK(mine[i].path == theirs[i].path);
    CHECK(mine[i].value == theirs[i].value);
    CHECK(mine[i].expression == theirs[i].expression);
    CHECK(mine[i].origin == theirs[i].origin);
    CHECK(mine[i].type == theirs[i].type);
  }
  const auto& p = m.diagram().params;
  REQUIRE(p.size() == f.diagram->params.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p[i].value == f.diagram->params[i].value);
    CHECK(p[i].expression == f.diagram->params[i].expression);
  }
}

std::set<std::string> remade(const blocksim::Model& m) {
  const auto& ids = m.last_reinit().block_ids;
  return {ids.begin(), ids.end()};
}

}  // namespace

TEST_CASE("Model::set: each kind of parameter evaluates only its dependents, no reload, and "
          "the run equals a fresh load with --set bit for bit") {
  struct Case {
    const char* path;
    const char* value;
    std::set<std::string> blocks;  // the blocks made again
    int evaluated;                 // params and attributes evaluated again
  };
  // a -> b -> outer.k (the subsystem element's k="b+1") -> outer.inner.m -> outer.inner.g.k
  const std::vector<Case> cases = {
      {"a", "5", {"outer.inner.g"}, 5},                           // number, top level
      {"b", "a*pi/4 - 1", {"outer.inner.g"}, 4},                  // expression
      {"v", "[3 -1]", {"src"}, 2},                                // vector
      {"outer.c", "[1, -2]", {"outer.inner.off"}, 2},             // vector, one level down
      {"sg", "-+", {"outer.inner.sum"}, 3},                       // string, via ${} twice
      {"outer.inner.m", "k*k", {"outer.inner.g"}, 2},             // param two levels down
      {"outer.inner.g.k", "0.5*m", {"outer.inner.g"}, 1},         // attribute two levels down
      {"outer.inner.sum.signs", "--", {"outer.inner.sum"}, 1},    // string attribute
      {"unused", "3", {}, 1},                                     // feeds nothing
  };
  for (const Case& c : cases) {
    const std::string what = std::string(c.path) + " = " + c.value;
    INFO(what);
    auto m = blocksim::Model::load(kTop);
    m.set(c.path, c.value);
    const std::string why = m.last_reinit().why;
    INFO(why);
    CHECK_FALSE(m.last_reloaded());
    CHECK_FALSE(m.last_recompiled());
    CHECK(remade(m) == c.blocks);
    CHECK(m.last_reinit().evaluated == c.evaluated);
    check_same_as_fresh(m);
  }
}

TEST_CASE("Model::set: a sequence of sets, each on the last, equals one fresh load with all, and "
          "the copy it started from is untouched") {
  auto m = blocksim::Model::load(kTop);
  const blocksim::Model before = m;  // shares the loaded and compiled model with m
  m.set("a", 4).set("outer.inner.g.k", "m/2").set("sg", "-+").set("a", "2*pi").set("outer.k", 3);
  CHECK_FALSE(m.last_reloaded());
  CHECK(remade(m) == std::set<std::string>{"outer.inner.g"});
  check_same_as_fresh(m);
  CHECK(before.overrides().empty());
  check_same_as_fresh(before);
}

TEST_CASE("Model::set: a size change or a param in a <log> name compiles anew, and a run setting "
          "loads anew and swaps the blocks in") {
  {
    auto m = blocksim::Model::load(kTop);
    m.set("w0", "[1 2 3]");  // Constant w: 2 -> 3 elements
    CHECK(m.last_recompiled());
    CHECK(m.last_reinit().why.find("block 'w' (Constant)") != std::string::npos);
    check_same_as_fresh(m);
    CHECK(m.run().columns().back() == "w[3]");
  }
  {
    auto m = blocksim::Model::load(kTop);
    m.set("lname", "pos");  // <log name="${lname}">
    CHECK(m.last_reloaded());
    CHECK(m.last_recompiled());
    check_same_as_fresh(m);
    CHECK(m.run().columns()[1] == "pos[1]");
  }
  {
    auto m = blocksim::Model::load(kTop);
    m.set("T", 0.5);  // t_end="T"
    CHECK(m.last_reloaded());
    CHECK_FALSE(m.last_recompiled());
    check_same_as_fresh(m);
    CHECK(m.run().t()[m.run().t().size() - 1] == 0.5);
  }
}

TEST_CASE("Model::set: a value that does not evaluate throws the loader's located error and "
          "leaves the model as it was") {
  auto m = blocksim::Model::load(kTop);
  m.set("a", 3);
  CHECK_THROWS_WITH_AS(m.set("b", "a*nope"), doctest::Contains("unknown name 'nope'"),
                       engine::DiagramError);
  // A --set is evaluated over the params before it: `v` comes after `a`, so a fresh load
  // refuses `a=v`, and so must the fast path (it resolves names only among earlier params).
  CHECK_THROWS_WITH_AS(m.set("a", "v"), doctest::Contains("unknown name 'v'"),
                       engine::DiagramError);
  CHECK(m.overrides() == Sets{{"a", "3"}});
  check_same_as_fresh(m);
}

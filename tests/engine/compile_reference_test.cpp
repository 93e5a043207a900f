// compile() against a slow reference kept here: on random diagrams the shapes, the execution
// order and the signal/state offsets must equal what the straightforward algorithms give —
// full sweeps over every connection and block until nothing changes (shape inference, as
// compile() did before it used a worklist) and Boost's topological sort of a port graph built
// edge by edge (the evaluation order). Plus the properties the order must have whatever the
// algorithm: every output exactly once, each after every output it feeds through from.

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/topological_sort.hpp>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/model/eval.h"
#include "engine/loading/expression.h"
#include "tests/support/make_block.h"

namespace {

using engine::Shape;

// ---- random diagrams ---------------------------------------------------------------------------

struct Spec {
  std::string type;
  engine::Attributes::Raw attrs;
  std::vector<std::string> inputs;  // port names
  bool delays = false;              // output has no feedthrough (may close a loop)
};

Spec random_spec(std::mt19937& rng, bool source_only) {
  const std::vector<Spec> menu = {
      {"Constant", {{"value", "2"}}, {}, false},
      {"Constant", {{"value", "[1 2 3]"}}, {}, false},
      {"Sine", {}, {}, false},
      {"Gain", {{"k", "2"}}, {"in"}, false},
      {"Gain", {{"k", "-0.5"}}, {"in"}, false},
      {"Gain", {{"k", "[1 2 3]"}}, {"in"}, false},
      {"Sum", {{"signs", "+-"}}, {"in1", "in2"}, false},
      {"Sum", {{"signs", "+++"}}, {"in1", "in2", "in3"}, false},
      {"Product", {{"ops", "**"}}, {"in1", "in2"}, false},
      {"Integrator", {}, {"in"}, true},
      {"Integrator", {}, {"in"}, true},
      {"UnitDelay", {{"period", "0.1"}}, {"in"}, true},
      {"UnitDelay", {{"period", "0.25"}, {"offset", "0.05"}}, {"in"}, true},
  };
  if (source_only)
    return menu[std::uniform_int_distribution<int>(0, 2)(rng)];
  return menu[std::uniform_int_distribution<int>(0, static_cast<int>(menu.size()) - 1)(rng)];
}

// A diagram of `n` blocks: every input is driven by an output of an earlier block or, with
// probability `feedback`, by the output of any delaying block (Integrator, UnitDelay), so it
// has loops but never an algebraic one. Signals are scalars or 3-vectors; shapes may still
// conflict (then compile() throws).
std::shared_ptr<engine::Diagram> random_diagram(unsigned seed, int n, double feedback) {
  std::mt19937 rng(seed);
  auto d = std::make_shared<engine::Diagram>("random_" + std::to_string(seed));
  std::vector<Spec> specs;
  std::vector<int> delaying;
  for (int i = 0; i < n; ++i) {
    specs.push_back(random_spec(rng, i == 0));
    if (specs.back().delays)
      delaying.push_back(i);
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const std::string id = "b" + std::to_string(i);
    d->add_block(tests::make_block(specs[i].type, specs[i].attrs, {}, id));
    for (const auto& port : specs[i].inputs) {
      int src = 0;
      if (!delaying.empty() && u(rng) < feedback)
        src = delaying[std::uniform_int_distribution<std::size_t>(0, delaying.size() - 1)(rng)];
      else
        src = std::uniform_int_distribution<int>(0, i - 1)(rng);
      d->connect("b" + std::to_string(src) + ".out", id + "." + port);
    }
  }
  return d;
}

// ---- the reference -------------------------------------------------------------------------------

struct Shapes {
  std::vector<std::vector<Shape>> in, out;
};

// Full sweeps: every connection copies a known source shape to an unknown destination, then
// every block infers; until nothing changes, first without and then with final_pass().
Shapes reference_shapes(const engine::CompiledDiagram& cd) {
  const int nb = cd.num_blocks();
  Shapes s;
  s.in.resize(nb);
  s.out.resize(nb);
  for (int b = 0; b < nb; ++b) {
    for (const auto& i : cd.layout(b).block->inputs()) s.in[b].push_back(i.shape);
    for (const auto& o : cd.layout(b).block->outputs()) s.out[b].push_back(o.shape);
  }
  auto sweep = [&](bool final_pass) {
    bool changed = false;
    for (const auto& e : cd.edges) {
      const Shape src = s.out[e.from_block][e.from_output];
      Shape& dst = s.in[e.to_block][e.to_input];
      if (src.known() && !dst.known()) {
        dst = src;
        changed = true;
      }
    }
    for (int b = 0; b < nb; ++b) {
      engine::SizeContext ctx(*cd.layout(b).block, s.in[b], s.out[b], final_pass);
      cd.layout(b).block->infer_sizes(ctx);
      changed = changed || ctx.changed();
    }
    return changed;
  };
  while (sweep(false)) {
  }
  while (sweep(true)) {
  }
  return s;
}

// Boost's topological sort of the port graph, arcs added one by one: connections, then per
// block and output the feedthrough arcs.
std::vector<std::pair<int, int>> reference_order(const engine::CompiledDiagram& cd) {
  const int nb = cd.num_blocks();
  std::vector<int> base(nb + 1, 0);
  for (int b = 0; b < nb; ++b)
    base[b + 1] = base[b] + static_cast<int>(cd.layout(b).block->inputs().size() +
                                              cd.layout(b).block->outputs().size());
  auto nin = [&](int b) { return static_cast<int>(cd.layout(b).block->inputs().size()); };
  boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS> g(base[nb]);
  for (const auto& e : cd.edges)
    boost::add_edge(base[e.from_block] + nin(e.from_block) + e.from_output,
                    base[e.to_block] + e.to_input, g);
  for (int b = 0; b < nb; ++b) {
    const engine::Block& blk = *cd.layout(b).block;
    for (int o = 0; o < static_cast<int>(blk.outputs().size()); ++o)
      for (int i = 0; i < nin(b); ++i)
        if (blk.outputs()[o].feedthrough.contains(engine::InputPort{i}))
          boost::add_edge(base[b] + i, base[b] + nin(b) + o, g);
  }
  std::vector<std::size_t> rev;
  boost::topological_sort(g, std::back_inserter(rev));
  std::vector<std::pair<int, int>> order;
  for (auto it = rev.rbegin(); it != rev.rend(); ++it) {
    const int v = static_cast<int>(*it);
    int b = 0;
    while (base[b + 1] <= v) ++b;
    if (v - base[b] >= nin(b))
      order.emplace_back(b, v - base[b] - nin(b));
  }
  return order;
}

// Everything compile() produced for `cd` equals the reference, and the order is valid.
void check_against_reference(const engine::CompiledDiagram& cd) {
  const engine::EvalTables& t = cd.tables;
  const int nb = cd.num_blocks();

  const Shapes ref = reference_shapes(cd);
  int signals = 0;
  for (int b = 0; b < nb; ++b) {
    const engine::BlockLayout& L = cd.layout(b);
    CAPTURE(L.id);
    for (std::size_t k = 0; k < ref.out[b].size(); ++k) {
      CHECK(t.output_shape[L.output_begin + k] == ref.out[b][k]);
      CHECK(t.output_offset[L.output_begin + k] == signals);  // outputs laid out in block order
      signals += std::max(0, ref.out[b][k].size());
    }
    for (std::size_t k = 0; k < ref.in[b].size(); ++k)
      CHECK(t.input_shape[L.input_begin + k] == ref.in[b][k]);
  }
  CHECK(t.num_signals == signals);
  for (const auto& e : cd.edges) {  // an input reads its driver's slot
    const engine::BlockLayout& S = cd.layout(e.from_block);
    const engine::BlockLayout& D = cd.layout(e.to_block);
    CHECK(t.input_offset[D.input_begin + e.to_input] == t.output_offset[S.output_begin + e.from_output]);
  }
  int x = 0, xd = 0, mem = 0, g = 0;
  for (int b = 0; b < nb; ++b) {  // states, memory and zero crossings back to back
    const engine::BlockLayout& L = cd.layout(b);
    CHECK(L.x_begin == x);
    CHECK(L.xd_begin == xd);
    CHECK(L.mem_begin == mem);
    CHECK(L.g_begin == g);
    x += L.x_size;
    xd += L.xd_size;
    mem += L.mem_size;
    g += L.g_size;
  }
  CHECK(t.num_x == x);

  const auto ref_order = reference_order(cd);
  REQUIRE(cd.order.size() == ref_order.size());
  std::vector<std::vector<int>> position(nb);
  for (int b = 0; b < nb; ++b) position[b].assign(cd.layout(b).block->outputs().size(), -1);
  for (std::size_t p = 0; p < cd.order.size(); ++p) {
    const engine::ExecEntry& e = cd.order[p];
    CHECK(e.block == ref_order[p].first);
    CHECK(e.output == ref_order[p].second);
    CHECK(e.rate == cd.layout(e.block).rate);
    CHECK(position[e.block][e.output] == -1);  // each output once
    position[e.block][e.output] = static_cast<int>(p);
  }
  std::vector<std::vector<int>> driver(nb);
  for (int b = 0; b < nb; ++b) driver[b].assign(cd.layout(b).block->inputs().size(), -1);
  for (std::size_t e = 0; e < cd.edges.size(); ++e)
    driver[cd.edges[e].to_block][cd.edges[e].to_input] = static_cast<int>(e);
  for (int b = 0; b < nb; ++b) {
    const engine::Block& blk = *cd.layout(b).block;
    for (int o = 0; o < static_cast<int>(blk.outputs().size()); ++o) {
      CHECK(position[b][o] >= 0);  // every output is computed
      for (int i = 0; i < static_cast<int>(blk.inputs().size()); ++i) {
        if (!blk.outputs()[o].feedthrough.contains(engine::InputPort{i}))
          continue;
        const auto& e = cd.edges[driver[b][i]];
        CHECK(position[e.from_block][e.from_output] < position[b][o]);
      }
    }
  }
}

}  // namespace

TEST_CASE("compile: shapes, order and offsets of random diagrams equal the sweep-and-sort reference") {
  int compiled = 0, rejected = 0;
  for (unsigned seed = 1; seed <= 120; ++seed) {
    const int n = 5 + static_cast<int>(seed * 37 % 200);
    const double feedback = (seed % 4) * 0.15;
    CAPTURE(seed);
    std::shared_ptr<const engine::CompiledDiagram> cd;
    try {
      cd = engine::compile(random_diagram(seed, n, feedback));
    } catch (const engine::DiagramError&) {
      ++rejected;  // conflicting shapes (e.g. a 3-vector into a Sum with a 4-vector)
      continue;
    }
    ++compiled;
    check_against_reference(*cd);
  }
  MESSAGE(compiled << " random diagrams compiled, " << rejected << " rejected");
  CHECK(compiled >= 60);
}

TEST_CASE("compile: a deep random chain with feedback equals the reference") {
  const auto cd = engine::compile(random_diagram(4242, 3000, 0.05));
  check_against_reference(*cd);
}

TEST_CASE("expression: a plain number reads bit for bit as muparser reads it") {
  // "(x)" goes through the parser, "x" and "[x]" through the direct reading.
  const engine::ExpressionScope s;
  std::mt19937_64 rng(7);
  std::vector<std::string> texts = {"0",      "-0",        "1",      "-1",       "0.1",
                                    "00012",  ".5",        "5.",     "-.25",     "1e-3",
                                    "1E+5",   "2.5e-300",  "4.9e-324", "1.7976931348623157e308",
                                    "123456789012345678901234567890", "0.30000000000000004"};
  const char* formats[] = {"%.17g", "%.3e", "%g", "%.20f", "%.1f", "%.25e"};
  for (int i = 0; i < 3000; ++i) {
    const double mag = std::pow(10.0, std::uniform_real_distribution<double>(-30, 30)(rng));
    const double v = std::uniform_real_distribution<double>(-1, 1)(rng) * mag;
    char buf[128];
    std::snprintf(buf, sizeof buf, formats[i % 6], v);
    texts.push_back(buf);
  }
  for (const std::string& text : texts) {
    CAPTURE(text);
    const double direct = s.evaluate_scalar(text);
    const double parsed = s.evaluate_scalar("(" + text + ")");
    CHECK(std::bit_cast<std::uint64_t>(direct) == std::bit_cast<std::uint64_t>(parsed));
    CHECK(std::bit_cast<std::uint64_t>(s.evaluate("[" + text + " 1]")(0)) ==
          std::bit_cast<std::uint64_t>(parsed));
  }
}

TEST_CASE("expression: the scope's parser sees every set() and copies evaluate on their own") {
  engine::ExpressionScope s;
  s.set("a", 1.0);
  CHECK(s.evaluate_scalar("a + 1") == 2.0);
  s.set("a", 5.0);  // after the parser was built
  CHECK(s.evaluate_scalar("a + 1") == 6.0);
  s.set("b", 2.0);
  CHECK(s.evaluate_scalar("a * b") == 10.0);
  engine::ExpressionScope t = s;
  t.set("a", 7.0);
  CHECK(s.evaluate_scalar("a + 1") == 6.0);
  CHECK(t.evaluate_scalar("a + 1") == 8.0);
  s = t;
  CHECK(s.evaluate_scalar("a + b") == 9.0);
  s.set("a", engine::Value::Constant(2, 1, 1.0));  // a vector: no longer a parser constant
  CHECK_THROWS_WITH_AS(s.evaluate_scalar("a + 1"), doctest::Contains("'a' is 2x1"),
                       engine::ExpressionError);
}
